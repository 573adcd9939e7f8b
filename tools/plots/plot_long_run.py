#!/usr/bin/python3
"""Plots a long run's frame log (semap run --frame-log FILE): surfels and labels, and semap's
device memory and the process's resident host memory, over frames, to show they stay bounded.

    /usr/bin/python3 tools/plots/plot_long_run.py frames.csv --out long_run.png [--summary]
"""
import argparse
import csv
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLUMNS = ("frame", "tracked", "surfels", "labels", "device_bytes", "host_rss_bytes", "wall_ms")


def read_log(path):
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        missing = [c for c in COLUMNS if c not in (reader.fieldnames or [])]
        if missing:
            sys.exit(f"plot_long_run: {path} lacks the columns {', '.join(missing)} (not a semap frame log?)")
        rows = [{k: float(r[k]) for k in COLUMNS} for r in reader]
    if not rows:
        sys.exit(f"plot_long_run: {path} has no frames")
    return rows


def summary(rows):
    """The figures for RESULTS.md: size at a few points and the growth over the last half."""
    n = len(rows)
    mib = 2.0**20
    half = rows[n // 2:]

    def slope(key):  # least-squares growth per 1000 frames over the second half
        xs = [r["frame"] for r in half]
        ys = [r[key] for r in half]
        mx, my = statistics.fmean(xs), statistics.fmean(ys)
        sxx = sum((x - mx) ** 2 for x in xs)
        return 1000 * sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx else 0.0

    lines = [f"frames {n}, tracked {int(sum(r['tracked'] for r in rows))}"]
    for frac in (0.1, 0.25, 0.5, 0.75, 1.0):
        r = rows[min(n - 1, int(frac * n) - 1 if frac < 1 else n - 1)]
        lines.append(f"frame {int(r['frame'])}: surfels {int(r['surfels'])}, labels {int(r['labels'])}, "
                     f"device {r['device_bytes'] / mib:.1f} MiB, host {r['host_rss_bytes'] / mib:.1f} MiB")
    lines.append(f"max: surfels {int(max(r['surfels'] for r in rows))}, labels {int(max(r['labels'] for r in rows))}, "
                 f"host {max(r['host_rss_bytes'] for r in rows) / mib:.1f} MiB")
    lines.append(f"second half, growth per 1000 frames: surfels {slope('surfels'):+.0f}, labels {slope('labels'):+.1f}, "
                 f"host {slope('host_rss_bytes') / mib:+.2f} MiB")
    lines.append(f"median frame {statistics.median(r['wall_ms'] for r in rows):.0f} ms")
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("csv", help="the frame log")
    parser.add_argument("--out", required=True, help="PNG to write")
    parser.add_argument("--summary", action="store_true", help="also print the figures for RESULTS.md")
    args = parser.parse_args()
    rows = read_log(args.csv)
    frames = [r["frame"] for r in rows]
    mib = 2.0**20

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 5.6), dpi=120, sharex=True)
    top.plot(frames, [r["surfels"] / 1000 for r in rows], color="#1f77b4", label="surfels (thousands)")
    top.set_ylabel("surfels (thousands)", color="#1f77b4")
    top.set_ylim(bottom=0)
    labels = top.twinx()
    labels.plot(frames, [r["labels"] for r in rows], color="#ff7f0e", label="labels")
    labels.set_ylabel("segment labels", color="#ff7f0e")
    labels.set_ylim(bottom=0)
    top.set_title("long run: map size and memory over frames")
    top.grid(alpha=0.3)

    bottom.plot(frames, [r["host_rss_bytes"] / mib for r in rows], color="#2ca02c", label="host resident memory")
    bottom.plot(frames, [r["device_bytes"] / mib for r in rows], color="#9467bd", label="semap device memory")
    bottom.set_ylabel("MiB")
    bottom.set_xlabel("frame")
    bottom.set_ylim(bottom=0)
    bottom.legend(loc="lower right")
    bottom.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.out)
    if args.summary:
        print(summary(rows))


if __name__ == "__main__":
    main()
