#!/usr/bin/python3
"""Splits the segment-wise modes' errors into the segmentation's share and the probability
fusion's, from the class and label maps `semantic_modes --dump` wrote.

  /usr/bin/python3 tools/plots/label_oracle.py OUT segment,geometric 30001,30002

On the pixels the map labelled (source 1) with ground truth, for each evaluated frame:
  - "oracle (frame)": each label given the ground-truth class most of its pixels have in that
    frame: the best any class per label could score with this segmentation;
  - "oracle (room)": the same with one class per label over all the room's evaluated frames
    (a label that spans two classes over time cannot be right on both);
  - errors the segmentation forces (the pixel's class is not its label's majority) against
    errors of the fusion (the label's majority is the pixel's class, the label's fused class is
    not), in points of pixel accuracy; and which true class the fusion errors fall on.
Mean over rooms of pixel and class average, in %.
"""
import glob
import os
import sys

import numpy as np

CLASSES = 14
NAMES = ["unknown", "bed", "books", "ceiling", "chair", "floor", "furniture", "objects", "painting", "sofa", "table",
         "tv", "wall", "window"]
NONE = 65535


def averages(truth, pred):
    conf = np.bincount(truth * CLASSES + pred, minlength=CLASSES * CLASSES).reshape(CLASSES, CLASSES)
    rows = conf.sum(1)
    present = rows > 0
    present[0] = False
    pixel = np.diag(conf)[1:].sum() / max(conf[1:].sum(), 1)
    return 100 * pixel, 100 * (np.diag(conf)[present] / rows[present]).mean()


def majority(keys, truth):
    """For each pixel, the most frequent truth among the pixels sharing its key."""
    _, inverse = np.unique(keys, return_inverse=True)
    counts = np.bincount(inverse * CLASSES + truth, minlength=(inverse.max() + 1) * CLASSES)
    return counts.reshape(-1, CLASSES).argmax(1)[inverse]


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__)
    import cv2
    out, modes, rooms = argv[0], argv[1].split(","), argv[2].split(",")
    for mode in modes:
        rows, wrong_by_class = [], np.zeros(CLASSES, np.int64)
        for room in rooms:
            folder = os.path.join(out, "dump", room)
            T, P, L, F = [], [], [], []
            for i, truth_png in enumerate(sorted(glob.glob(os.path.join(folder, "truth_*.png")))):
                stem = truth_png.rsplit("_", 1)[1]
                truth = cv2.imread(truth_png, cv2.IMREAD_UNCHANGED).astype(np.int64).ravel()
                pred = cv2.imread(os.path.join(folder, f"{mode}_{stem}"), cv2.IMREAD_UNCHANGED).astype(np.int64).ravel()
                src = cv2.imread(os.path.join(folder, f"{mode}_source_{stem}"), cv2.IMREAD_UNCHANGED).ravel()
                labels_png = os.path.join(folder, f"{mode}_labels_{stem}")
                if not os.path.exists(labels_png):
                    sys.exit(f"label_oracle: {labels_png} missing (semantic_modes --dump of a build with label dumps)")
                labels = cv2.imread(labels_png, cv2.IMREAD_UNCHANGED).astype(np.int64).ravel()
                keep = (truth > 0) & (src == 1) & (labels != NONE)
                T.append(truth[keep]), P.append(pred[keep]), L.append(labels[keep]), F.append(np.full(keep.sum(), i))
            T, P, L, F = (np.concatenate(a) for a in (T, P, L, F))
            frame_oracle = majority(L * 1000 + F, T)
            room_oracle = majority(L, T)
            seg_forced = frame_oracle != T
            fusion_wrong = (~seg_forced) & (P != T)
            np.add.at(wrong_by_class, T[fusion_wrong], 1)
            rows.append([*averages(T, P), *averages(T, frame_oracle), *averages(T, room_oracle),
                         100 * seg_forced.mean(), 100 * fusion_wrong.mean(), 100 * ((P != T) & seg_forced).mean()])
        m = np.mean(rows, 0)
        print(f"{mode}: map pixels: pixel {m[0]:.1f} class {m[1]:.1f} | oracle (frame) pixel {m[2]:.1f} class {m[3]:.1f}"
              f" | oracle (room) pixel {m[4]:.1f} class {m[5]:.1f} | errors forced by the segmentation "
              f"{m[6]:.1f} points, by the fusion {m[7]:.1f} points")
        total = wrong_by_class.sum()
        top = np.argsort(-wrong_by_class)[:6]
        print("  fusion errors by true class: " + ", ".join(
            f"{NAMES[c]} {100 * wrong_by_class[c] / max(total, 1):.0f} %" for c in top if wrong_by_class[c]))


if __name__ == "__main__":
    main(sys.argv[1:])
