"""Frame-wise segmentation metrics from a confusion matrix (DESIGN.md evaluation protocol).

Pixels (or 8x8 cells) whose ground truth is 0 (unknown) are ignored; a prediction
of 0 on a known pixel counts as wrong. Over all frames of the split:
  pixel_acc  = correct / known
  class_acc  = mean over classes present in the ground truth of their recall
  miou       = mean over the same classes of TP / (TP + FP + FN)
"""
import numpy as np

CLASS_NAMES = ["unknown", "bed", "books", "ceiling", "chair", "floor", "furniture",
               "objects", "painting", "sofa", "table", "tv", "wall", "window"]


class Confusion:
    def __init__(self, num_classes=len(CLASS_NAMES)):
        self.n = num_classes
        self.m = np.zeros((num_classes, num_classes), np.int64)   # [truth, prediction]

    def add(self, truth, pred):
        truth = np.asarray(truth).ravel().astype(np.int64)
        pred = np.asarray(pred).ravel().astype(np.int64)
        keep = truth != 0
        self.m += np.bincount(truth[keep] * self.n + pred[keep],
                              minlength=self.n * self.n).reshape(self.n, self.n)

    def summary(self):
        m = self.m
        tp = np.diag(m).astype(np.float64)
        gt = m.sum(axis=1).astype(np.float64)
        pr = m.sum(axis=0).astype(np.float64)
        present = gt > 0
        present[0] = False
        known = gt[1:].sum()
        recall = np.divide(tp, gt, out=np.zeros_like(tp), where=gt > 0)
        union = gt + pr - tp
        iou = np.divide(tp, union, out=np.zeros_like(tp), where=union > 0)
        return {
            "pixel_acc": float(tp[1:].sum() / known) if known else 0.0,
            "class_acc": float(recall[present].mean()) if present.any() else 0.0,
            "miou": float(iou[present].mean()) if present.any() else 0.0,
            "cells": int(known),
            "per_class": {CLASS_NAMES[c]: {"acc": float(recall[c]), "iou": float(iou[c]),
                                           "count": int(gt[c])}
                          for c in range(1, self.n) if present[c]},
        }


def upsample_nearest(cells, factor=8):
    """[h, w] class map -> [h*factor, w*factor], each cell repeated (nearest neighbour)."""
    return np.repeat(np.repeat(cells, factor, axis=0), factor, axis=1)
