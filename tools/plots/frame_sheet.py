#!/usr/bin/python3
"""A contact sheet of frames, the network's labels and the map's, from a `semap run --save-every K`
results folder: the chosen views/frame_*.png stacked, each under a line naming its frame, and the
class legend of frame_final.png under them (the views' frame pictures carry none).

  /usr/bin/python3 tools/plots/frame_sheet.py RESULTS --out SHEET.png [--frames 4] [--title TEXT] [--scale 0.5]

--frames N picks N pictures spread evenly over views/ (first and last included).
"""
import argparse
import glob
import os
import sys

import cv2
import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results")
    ap.add_argument("--out", required=True)
    ap.add_argument("--frames", type=int, default=4)
    ap.add_argument("--title", default="")
    ap.add_argument("--scale", type=float, default=0.5, help="the sheet's size against the frame pictures")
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
