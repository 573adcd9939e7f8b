"""Training data: TUM-layout room folders with per-pixel class labels.

Layout (what `semap synth --training-set` writes, and what a user's own data,
for example NYUv2 converted, must look like):

    DIR/train/<room>/rgb/<stem>.png      8-bit RGB (any size with the 4:3 aspect)
    DIR/train/<room>/labels/<stem>.png   uint8 class ids 0..13 (0 = unknown), same size
    DIR/val/<room>/...                   held-out rooms, same layout

Frames are the stems present in both rgb/ and labels/. Images that are not
320x240 are resized (RGB: area; labels: nearest) before the block labels are made.

Block labels (paper section IV: "the label which mostly occupies the area"): the
class of each 8x8 block of the 320x240 label image is the most frequent class among
its KNOWN pixels (ids 1..13); a tie goes to the lowest class id; a block whose
pixels are all unknown (0) is labelled 0 and ignored by the loss and the metrics.

Decoded frames are cached as .npy files (uint8) so later runs skip PNG decoding.
"""
import hashlib
import os

import cv2
import numpy as np

WIDTH, HEIGHT = 320, 240
BLOCK = 8
NUM_CLASSES = 14


def block_labels(labels, block=BLOCK, num_classes=NUM_CLASSES):
    """Majority known class of each block x block tile of labels [H, W] (uint8)."""
    h, w = labels.shape
    assert h % block == 0 and w % block == 0, (h, w, block)
    bh, bw = h // block, w // block
    tiles = labels.reshape(bh, block, bw, block).transpose(0, 2, 1, 3).reshape(bh * bw, -1)
    idx = np.arange(bh * bw)[:, None] * num_classes + tiles.astype(np.int64)
    counts = np.bincount(idx.ravel(), minlength=bh * bw * num_classes).reshape(bh * bw, num_classes)
    known = counts[:, 1:]
    out = np.argmax(known, axis=1) + 1          # argmax returns the first maximum: lowest id
    out[known.sum(axis=1) == 0] = 0
    return out.reshape(bh, bw).astype(np.uint8)


def find_frames(split_dir):
    """Sorted (rgb_path, label_path) pairs of every room folder under split_dir."""
    pairs = []
    if not os.path.isdir(split_dir):
        raise FileNotFoundError(f"no such folder: {split_dir}")
    for room in sorted(os.listdir(split_dir)):
        rgb_dir = os.path.join(split_dir, room, "rgb")
        lab_dir = os.path.join(split_dir, room, "labels")
        if not (os.path.isdir(rgb_dir) and os.path.isdir(lab_dir)):
            continue
        rgb = {os.path.splitext(f)[0] for f in os.listdir(rgb_dir) if f.endswith(".png")}
        lab = {os.path.splitext(f)[0] for f in os.listdir(lab_dir) if f.endswith(".png")}
        for stem in sorted(rgb & lab):
            pairs.append((os.path.join(rgb_dir, stem + ".png"), os.path.join(lab_dir, stem + ".png")))
    if not pairs:
        raise FileNotFoundError(f"no frames with rgb/ and labels/ under {split_dir}")
    return pairs


def load_frame(rgb_path, label_path):
    """(rgb [240,320,3] uint8 RGB order, labels [240,320] uint8)."""
    bgr = cv2.imread(rgb_path, cv2.IMREAD_COLOR)
    if bgr is None:
        raise IOError(f"cannot read {rgb_path}")
    lab = cv2.imread(label_path, cv2.IMREAD_UNCHANGED)
    if lab is None:
        raise IOError(f"cannot read {label_path}")
    if lab.ndim != 2 or lab.dtype != np.uint8:
        raise ValueError(f"{label_path}: expected a single-channel 8-bit label image")
    if lab.shape != bgr.shape[:2]:
        raise ValueError(f"{label_path}: size {lab.shape} differs from its RGB {bgr.shape[:2]}")
    if lab.max() >= NUM_CLASSES:
        raise ValueError(f"{label_path}: class id {lab.max()} >= {NUM_CLASSES}")
    if bgr.shape[:2] != (HEIGHT, WIDTH):
        bgr = cv2.resize(bgr, (WIDTH, HEIGHT), interpolation=cv2.INTER_AREA)
        lab = cv2.resize(lab, (WIDTH, HEIGHT), interpolation=cv2.INTER_NEAREST)
    return cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB), lab


class Split:
    """All frames of one split in memory: rgb [N,240,320,3], blocks [N,30,40], labels [N,240,320]."""

    def __init__(self, split_dir, cache_dir=None, keep_full_labels=True, limit=None):
        pairs = find_frames(split_dir)
        if limit:
            # An even subsample over all rooms, deterministic.
            step = max(1, len(pairs) // limit)
            pairs = pairs[::step][:limit]
        self.pairs = pairs
        cache = None
        if cache_dir:
            key = hashlib.sha1()
            for r, l in pairs:
                key.update(f"{os.path.abspath(r)}:{os.path.getsize(r)}:{os.path.getmtime(r)}:"
                           f"{os.path.abspath(l)}:{os.path.getsize(l)}:{os.path.getmtime(l)}".encode())
            os.makedirs(cache_dir, exist_ok=True)
            cache = os.path.join(cache_dir, key.hexdigest()[:16])
        if cache and os.path.exists(cache + ".done"):
            self.rgb = np.load(cache + "_rgb.npy", mmap_mode="r")
            self.blocks = np.load(cache + "_blocks.npy")
            self.labels = np.load(cache + "_labels.npy", mmap_mode="r") if keep_full_labels else None
            return
        n = len(pairs)
        self.rgb = np.empty((n, HEIGHT, WIDTH, 3), np.uint8)
        self.blocks = np.empty((n, HEIGHT // BLOCK, WIDTH // BLOCK), np.uint8)
        self.labels = np.empty((n, HEIGHT, WIDTH), np.uint8)
        for i, (r, l) in enumerate(pairs):
            self.rgb[i], self.labels[i] = load_frame(r, l)
            self.blocks[i] = block_labels(self.labels[i])
        if cache:
            np.save(cache + "_rgb.npy", self.rgb)
            np.save(cache + "_blocks.npy", self.blocks)
            np.save(cache + "_labels.npy", self.labels)
            open(cache + ".done", "w").close()
        if not keep_full_labels:
            self.labels = None

    def __len__(self):
        return len(self.blocks)
