#!/usr/bin/python3
"""The Low-Res Net alone, frame-wise, on the reserved evaluation rooms: issue 12's network
figures. For each seed, `semap segment synth:SEED --max-frames 300 --every 10` runs the model on
frames 10, 20, ..., 300 of the room's 300-frame handheld sequence (the frames the semantic_modes
benchmark evaluates) and scores them against the rendered labels at 320×240 (cells upsampled ×8)
and at 40×30; this script keeps each room's stats.json (resumable: a room already done is read
back, unless --fresh) and prints the mean and standard deviation over rooms of pixel accuracy,
class average and mIoU, and the mean per class (a class absent from a room is left out of that
room's mean).

    /usr/bin/python3 benchmarks/cnn/network_rooms.py --semap build/semap --out OUT [--model FILE.onnx]
"""
import argparse
import json
import math
import pathlib
import statistics
import subprocess
import sys

CLASSES = ["bed", "books", "ceiling", "chair", "floor", "furniture", "objects", "painting", "sofa", "table", "tv",
           "wall", "window"]


def parse_seeds(text):
    seeds = []
    for part in text.split(","):
        lo, _, hi = part.partition("-")
        seeds += list(range(int(lo), int(hi or lo) + 1))
    return seeds


def room(args, seed):
    out = pathlib.Path(args.out) / str(seed)
    stats = out / "stats.json"
    if stats.exists() and not args.fresh:
        j = json.loads(stats.read_text())
        if j.get("frames") == args.frames // args.every:
            return j
    cmd = [args.semap, "segment", f"synth:{seed}", "--max-frames", str(args.frames), "--every", str(args.every),
           "--out", str(out)]
    if args.model:
        cmd += ["--model", args.model]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return json.loads(stats.read_text())


def mean_sd(values):
    values = [v for v in values if v is not None and not math.isnan(v)]
    if not values:
        return float("nan"), float("nan")
    return statistics.fmean(values), statistics.stdev(values) if len(values) > 1 else 0.0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--semap", default="build/semap")
    ap.add_argument("--out", required=True, help="folder for each room's class maps and stats.json")
    ap.add_argument("--model", help="ONNX file (default: the model built into semap)")
    ap.add_argument("--seeds", default="7001-7010")
    ap.add_argument("--frames", type=int, default=300)
    ap.add_argument("--every", type=int, default=10)
    ap.add_argument("--fresh", action="store_true", help="rerun rooms already done")
    ap.add_argument("--json", help="write the summary here")
    args = ap.parse_args()

    rooms = {}
    for seed in parse_seeds(args.seeds):
        rooms[seed] = room(args, seed)
        s = rooms[seed]["semantic"]
        print(f"room {seed}: pixel {100 * s['pixel_acc']:.1f} class {100 * s['class_acc']:.1f} "
              f"mIoU {100 * s['miou']:.1f}", file=sys.stderr)

    summary = {"seeds": list(rooms), "frames": args.frames, "every": args.every, "model": args.model or "shipped"}
    for res, key in (("320x240", "semantic"), ("40x30", "semantic_cells")):
        block = {}
        for metric in ("pixel_acc", "class_acc", "miou"):
            block[metric] = mean_sd([r[key][metric] for r in rooms.values()])
        block["per_class"] = {c: mean_sd([r[key]["per_class"].get(c) for r in rooms.values()])[0]
                              for c in CLASSES}
        summary[res] = block
    print(f"{len(rooms)} rooms (seeds {args.seeds}), {args.frames} frames each, every {args.every}th evaluated")
    for res in ("320x240", "40x30"):
        b = summary[res]
        print(f"{res}: pixel {100 * b['pixel_acc'][0]:.1f} ± {100 * b['pixel_acc'][1]:.1f}, class "
              f"{100 * b['class_acc'][0]:.1f} ± {100 * b['class_acc'][1]:.1f}, mIoU {100 * b['miou'][0]:.1f} ± "
              f"{100 * b['miou'][1]:.1f}")
    print("| class | " + " | ".join(CLASSES) + " |")
    print("|---" * (len(CLASSES) + 1) + "|")
    print("| accuracy at 320×240 | " + " | ".join(f"{100 * summary['320x240']['per_class'][c]:.1f}" for c in CLASSES)
          + " |")
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(summary, indent=1))


if __name__ == "__main__":
    main()
