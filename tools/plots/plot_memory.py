#!/usr/bin/python3
"""Plots the class-probability memory per frame, segment-wise against per-surfel, like the
paper's memory figure, from the memory.csv that benchmarks/pipeline/semantic_modes writes.

    /usr/bin/python3 tools/plots/plot_memory.py results/modes/memory.csv --mode segment --out memory.png
"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("csv", help="memory.csv (mode,seed,frame,surfels,labels,prob_bytes_segment,prob_bytes_surfel)")
    parser.add_argument("--mode", default="segment", help="which mode's rows to plot")
    parser.add_argument("--seed", type=int, default=None, help="one room (default: the first in the file)")
    parser.add_argument("--out", required=True, help="PNG to write")
    args = parser.parse_args()

    rows = []
    with open(args.csv, newline="") as f:
        for r in csv.DictReader(f):
            if r["mode"] == args.mode:
                rows.append(r)
    if not rows:
        sys.exit(f"plot_memory: no rows of mode '{args.mode}' in {args.csv}")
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
