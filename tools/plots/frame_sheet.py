#!/usr/bin/python3
"""A contact sheet of frames, the network's labels and the map's, from a `semap run --save-every K`
results folder: the chosen views/frame_*.png stacked, each under a line naming its frame, and the
class legend of frame_final.png under them (the views' frame pictures carry none).

  /usr/bin/python3 tools/plots/frame_sheet.py RESULTS --out SHEET.png [--frames 4] [--title TEXT] [--scale 0.5]
      [--no-input]

--no-input leaves out the input panel (the first third of each frame picture): for sheets of data
that may not be copied, such as the real sequences of ../shared/data.

--frames N picks N pictures spread evenly over views/ (first and last included).
"""
import argparse
import glob
import os
import sys

import cv2
import numpy as np


CLASSES = ["bed", "books", "ceiling", "chair", "floor", "furniture", "objects", "painting", "sofa", "table", "tv", "wall",
           "window"]
COLOURS = [(17, 128, 128), (247, 53, 58), (101, 27, 201), (52, 62, 246), (230, 230, 237), (252, 71, 38),
           (252, 32, 128), (51, 54, 148), (221, 180, 143), (65, 248, 68), (254, 213, 48), (150, 150, 150),
           (45, 255, 254)]  # RGB, DESIGN.md's palette (engine/base/classes.hpp)


def draw_legend(width):
    """The class legend for a sheet narrower than the frame pictures' own."""
    entry, row = 200, 40
    per_row = max(1, (width - 10) // entry)
    rows = (len(CLASSES) + per_row - 1) // per_row
    band = np.full((rows * row + 10, width, 3), 255, np.uint8)
    for i, (name, rgb) in enumerate(zip(CLASSES, COLOURS)):
        x, y = 10 + (i % per_row) * entry, 10 + (i // per_row) * row
        cv2.rectangle(band, (x, y), (x + 24, y + 24), rgb[::-1], cv2.FILLED)
        cv2.rectangle(band, (x, y), (x + 24, y + 24), (0, 0, 0), 1)
        cv2.putText(band, name, (x + 34, y + 21), cv2.FONT_HERSHEY_SIMPLEX, 0.8, (0, 0, 0), 1, cv2.LINE_AA)
    return band


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results")
    ap.add_argument("--out", required=True)
    ap.add_argument("--frames", type=int, default=4)
    ap.add_argument("--title", default="")
    ap.add_argument("--scale", type=float, default=0.5, help="the sheet's size against the frame pictures")
    ap.add_argument("--no-input", action="store_true", help="leave out the input panel")
    args = ap.parse_args()

    views = sorted(glob.glob(os.path.join(args.results, "views", "frame_*.png")))
    final = os.path.join(args.results, "frame_final.png")
    if not views or not os.path.exists(final):
        sys.exit(f"frame_sheet: {args.results} has no views/frame_*.png or frame_final.png (semap run --save-every K)")
    n = min(args.frames, len(views))
    picks = [views[round(i * (len(views) - 1) / max(n - 1, 1))] for i in range(n)]
    images = [cv2.imread(p) for p in picks]
    h, w = images[0].shape[:2]
    final_img = cv2.imread(final)
    if final_img.shape[1] != w or final_img.shape[0] <= h:
        sys.exit(f"frame_sheet: {final} is not a frame picture with a legend under it ({w} wide, over {h} tall)")
    legend = final_img[h:]
    if args.no_input:
        images = [img[:, w // 3:] for img in images]
        w -= w // 3
        legend = draw_legend(w)
    rows = []
    if args.title:
        bar = np.full((44, w, 3), 255, np.uint8)
        cv2.putText(bar, args.title, (8, 30), cv2.FONT_HERSHEY_SIMPLEX, 0.9, (0, 0, 0), 2, cv2.LINE_AA)
        rows.append(bar)
    for path, img in zip(picks, images):
        name = os.path.basename(path)[len("frame_"):-len(".png")]
        bar = np.full((30, w, 3), 235, np.uint8)
        cv2.putText(bar, f"frame {int(name)}", (8, 22), cv2.FONT_HERSHEY_SIMPLEX, 0.65, (0, 0, 0), 1, cv2.LINE_AA)
        rows += [bar, img]
    rows.append(legend)
    sheet = np.vstack(rows)
    if args.scale != 1.0:
        sheet = cv2.resize(sheet, None, fx=args.scale, fy=args.scale, interpolation=cv2.INTER_AREA)
    if not cv2.imwrite(args.out, sheet):
        sys.exit(f"frame_sheet: cannot write {args.out}")
    print(f"{args.out}: {len(picks)} frames, {sheet.shape[1]}x{sheet.shape[0]}")


if __name__ == "__main__":
    main()
