"""Training data: TUM-layout room folders with per-pixel class labels.

Layout (what `semap synth --training-set` and make_data.py write, and what a user's own
labelled real data, for example NYUv2 converted, must look like; see README.md):

    DIR/train/<room>/rgb/<stem>.png      8-bit RGB (any size with the 4:3 aspect, e.g. 640x480)
    DIR/train/<room>/labels/<stem>.png   single-channel uint8 class ids 0..13 (0 = unknown), same size
    DIR/train/<room>/depth/<stem>.png    optional, not read (the CNN sees RGB only)
    DIR/val/<room>/...                   held-out rooms, same layout

Frames are the stems present in both rgb/ and labels/. Images that are not
320x240 are resized (RGB: area; labels: nearest) before the block labels are made.
Every room folder's synthetic seed is checked (seeds.py): rooms with a reserved
evaluation seed are refused.

Block labels (paper section IV: "the label which mostly occupies the area"): the
class of each 8x8 block of the 320x240 label image is the most frequent class among
its KNOWN pixels (ids 1..13); a tie goes to the lowest class id; a block whose
pixels are all unknown (0) is labelled 0 and ignored by the loss and the metrics.

Decoded frames are cached as .npy files (uint8) so later runs skip PNG decoding.
"""
import hashlib
import os
import sys

import cv2
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import seeds  # noqa: E402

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


def room_dirs(split_dir):
    """Sorted room folders (with rgb/ and labels/) of a split folder."""
    if not os.path.isdir(split_dir):
        raise FileNotFoundError(f"no such folder: {split_dir}")
    return [os.path.join(split_dir, r) for r in sorted(os.listdir(split_dir))
            if os.path.isdir(os.path.join(split_dir, r, "rgb"))
            and os.path.isdir(os.path.join(split_dir, r, "labels"))]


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
    """All frames of one split: rgb [N,240,320,3], blocks [N,30,40], labels [N,240,320] (uint8).

    With a cache folder the arrays are memory-mapped .npy files (written once, then reused);
    without one they are decoded into memory. room[i] is the index into rooms of frame i,
    seeds[r] the (kind, seed) of room r (seeds.room_seed); reserved seeds raise SeedError.
    """

    def __init__(self, split_dir, cache_dir=None, keep_full_labels=True, limit=None):
        self.split_dir = split_dir
        self.rooms = room_dirs(split_dir)
        self.seeds = [seeds.room_seed(r) for r in self.rooms]
        seeds.check_rooms(self.rooms, os.path.basename(os.path.normpath(split_dir)) or split_dir)
        pairs = find_frames(split_dir)
        if limit:
            # An even subsample over all rooms, deterministic.
            step = max(1, len(pairs) // limit)
            pairs = pairs[::step][:limit]
        self.pairs = pairs
        index = {os.path.normpath(r): i for i, r in enumerate(self.rooms)}
        self.room = np.array([index[os.path.normpath(os.path.dirname(os.path.dirname(r)))] for r, _ in pairs],
                             np.int32)
        cache = None
        if cache_dir:
            key = hashlib.sha1()
            for r, l in pairs:
                key.update(f"{os.path.abspath(r)}:{os.path.getsize(r)}:{os.path.getmtime(r)}:"
                           f"{os.path.abspath(l)}:{os.path.getsize(l)}:{os.path.getmtime(l)}".encode())
            os.makedirs(cache_dir, exist_ok=True)
            cache = os.path.join(cache_dir, key.hexdigest()[:16])
        if cache and not os.path.exists(cache + ".done"):
            n = len(pairs)
            arrays = {name: np.lib.format.open_memmap(cache + f"_{name}.npy.tmp", mode="w+", dtype=np.uint8,
                                                      shape=shape)
                      for name, shape in (("rgb", (n, HEIGHT, WIDTH, 3)),
                                          ("blocks", (n, HEIGHT // BLOCK, WIDTH // BLOCK)),
                                          ("labels", (n, HEIGHT, WIDTH)))}
            self._decode(pairs, arrays["rgb"], arrays["blocks"], arrays["labels"])
            for name, a in arrays.items():
                a.flush()
                del a
                os.replace(cache + f"_{name}.npy.tmp", cache + f"_{name}.npy")
            del arrays
            open(cache + ".done", "w").close()
        if cache:
            self.rgb = np.load(cache + "_rgb.npy", mmap_mode="r")
            self.blocks = np.load(cache + "_blocks.npy")
            self.labels = np.load(cache + "_labels.npy", mmap_mode="r") if keep_full_labels else None
            return
        n = len(pairs)
        self.rgb = np.empty((n, HEIGHT, WIDTH, 3), np.uint8)
        self.blocks = np.empty((n, HEIGHT // BLOCK, WIDTH // BLOCK), np.uint8)
        self.labels = np.empty((n, HEIGHT, WIDTH), np.uint8)
        self._decode(pairs, self.rgb, self.blocks, self.labels)
        if not keep_full_labels:
            self.labels = None

    @staticmethod
    def _decode(pairs, rgb, blocks, labels):
        for i, (r, l) in enumerate(pairs):
            rgb[i], labels[i] = load_frame(r, l)
            blocks[i] = block_labels(labels[i])

    def __len__(self):
        return len(self.blocks)

    def source(self):
        """Per frame: "handheld" (a sequence's frames), "views" (--training-set) or "real"."""
        names = {"sequence": "handheld", "training-set": "views", "real": "real"}
        kinds = np.array([names[k] for k, _ in self.seeds])
        return kinds[self.room]


class Frames:
    """Several splits (e.g. DIR1/train and DIR2/train) seen as one indexable set of frames."""

    def __init__(self, splits):
        self.splits = list(splits)
        self.offsets = np.cumsum([0] + [len(s) for s in self.splits])
        self.blocks = np.concatenate([s.blocks for s in self.splits])
        self.source = np.concatenate([s.source() for s in self.splits])
        self.rooms = sum((s.rooms for s in self.splits), [])
        self.seeds = sum((s.seeds for s in self.splits), [])

    def __len__(self):
        return int(self.offsets[-1])

    def locate(self, i):
        k = int(np.searchsorted(self.offsets, i, side="right") - 1)
        return self.splits[k], int(i - self.offsets[k])

    def frame(self, i):
        """(rgb [240,320,3], labels [240,320]) of frame i (labels: None if not kept)."""
        s, j = self.locate(i)
        return np.asarray(s.rgb[j]), (None if s.labels is None else np.asarray(s.labels[j]))

    def rgb(self, idx):
        return np.stack([self.frame(int(i))[0] for i in idx])
