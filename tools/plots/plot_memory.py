#!/usr/bin/python3
"""Plots the class-probability memory per frame, segment-wise against per-surfel, like the
paper's memory figure, from the memory.csv that benchmarks/pipeline/semantic_modes writes.

    /usr/bin/python3 tools/plots/plot_memory.py results/modes/memory.csv --mode segment --out memory.png
    /usr/bin/python3 tools/plots/plot_memory.py results/modes/memory.csv --rooms --limit 0.1 --out ratio.png

The first draws one room's two storages in MiB; --rooms draws the ratio (percent) of every room in
the file over the frames, with a line at --limit.
"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def plot_rooms(rows, args):
    by_seed = {}
    for r in rows:
        by_seed.setdefault(int(r["seed"]), []).append(r)
    fig, ax = plt.subplots(figsize=(6, 3.6), dpi=120)
    finals = []
    for seed, rs in sorted(by_seed.items()):
        frames = [int(r["frame"]) for r in rs]
        ratio = [100.0 * int(r["prob_bytes_segment"]) / max(1, int(r["prob_bytes_surfel"])) for r in rs]
        ax.plot(frames, ratio, linewidth=1, label=str(seed))
        finals.append(ratio[-1])
    if args.limit is not None:
        ax.axhline(args.limit, color="black", linestyle="--", linewidth=1, label=f"{args.limit:g} %")
    ax.set_xlabel("frame")
    ax.set_ylabel("segment-wise / per-surfel storage (%)")
    ax.set_ylim(0, max(0.3, 1.2 * max(finals)))
    mean = sum(finals) / len(finals)
    ax.set_title(f"{len(by_seed)} rooms, mode {args.mode}: at the last frame {mean:.3f} % on average "
                 f"({min(finals):.3f}-{max(finals):.3f})", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(args.out)
    print(f"wrote {args.out}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("csv", help="memory.csv (mode,seed,frame,surfels,labels,prob_bytes_segment,prob_bytes_surfel)")
    parser.add_argument("--mode", default="segment", help="which mode's rows to plot")
    parser.add_argument("--seed", type=int, default=None, help="one room (default: the first in the file)")
    parser.add_argument("--rooms", action="store_true", help="the ratio of every room in the file, in percent")
    parser.add_argument("--limit", type=float, default=None, help="with --rooms: a line at this percentage")
    parser.add_argument("--out", required=True, help="PNG to write")
    args = parser.parse_args()

    rows = []
    with open(args.csv, newline="") as f:
        for r in csv.DictReader(f):
            if r["mode"] == args.mode:
                rows.append(r)
    if not rows:
        sys.exit(f"plot_memory: no rows of mode '{args.mode}' in {args.csv}")
    if args.rooms:
        plot_rooms(rows, args)
        return
    seed = args.seed if args.seed is not None else int(rows[0]["seed"])
    rows = [r for r in rows if int(r["seed"]) == seed]
    frames = [int(r["frame"]) for r in rows]
    segment = [int(r["prob_bytes_segment"]) / 2**20 for r in rows]
    surfel = [int(r["prob_bytes_surfel"]) / 2**20 for r in rows]

    fig, ax = plt.subplots(figsize=(6, 3.6), dpi=120)
    ax.plot(frames, surfel, label="per-surfel (surfels x N floats)", color="#d62728")
    ax.plot(frames, segment, label="segment-wise (labels x (N+1) floats)", color="#1f77b4")
    ax.set_yscale("log")
    ax.set_xlabel("frame")
    ax.set_ylabel("class probabilities (MiB)")
    last = rows[-1]
    ratio = 100.0 * int(last["prob_bytes_segment"]) / max(1, int(last["prob_bytes_surfel"]))
    ax.set_title(f"room {seed}: {last['labels']} labels vs {last['surfels']} surfels ({ratio:.3f}%)", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
