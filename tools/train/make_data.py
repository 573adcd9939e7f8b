"""Generates the Low-Res Net's synthetic training data: random views and handheld frames.

  /usr/bin/python3 tools/train/make_data.py --semap build/semap --out /work/data/synth12 \
      [--views-rooms 440 --views-per-room 24 --views-seed 2027] \
      [--handheld-train 20000:20400 --handheld-val 30000:30020 --handheld-frames 300 --every 10]

Writes two data folders, each with train/ and val/ room folders (dataset.py's layout):

  OUT/views/     `semap synth --training-set` (random views, mostly aimed at furniture,
                 split by room; the last rooms are val/)
  OUT/handheld/  frames of `semap synth --out D --seed S --frames N` handheld sequences
                 (the evaluation's camera motion), every K-th frame, one folder per seed:
                 train/seq_S for the --handheld-train seeds, val/seq_S for --handheld-val

and OUT/manifest.json (every room folder, its seed and frame count, the class histogram of
the 8x8 training cells per split and source, generation times). Reserved evaluation seeds
(seeds.RESERVED_SEEDS) are refused, and no seed may be in both splits.

Handheld training frames: `semap synth --out` renders every frame of a sequence, so keeping
every 10th would render 10x more than is kept. `semap synth --sheet` renders only the frames
it shows (frame i * N / rows), and its label column is the exact palette, so the training
frames are read back from a contact sheet: labels by palette colour (checked exact), RGB from
the first column. The sheet writes the frame name over the RGB's top-left corner (x 4..144,
y 4..18 at 320x240); those pixels are inpainted and their labels set to unknown (0), so the
loss never sees the text's cells. Validation frames use `semap synth --out` itself (clean).
Resumable: finished rooms are skipped.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import cv2
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dataset  # noqa: E402
import seeds  # noqa: E402
from metrics import CLASS_NAMES  # noqa: E402

PALETTE = [(0, 0, 0), (17, 128, 128), (247, 53, 58), (101, 27, 201), (52, 62, 246), (230, 230, 237),
           (252, 71, 38), (252, 32, 128), (51, 54, 148), (221, 180, 143), (65, 248, 68), (254, 213, 48),
           (150, 150, 150), (45, 255, 254)]
# contact_sheet.cpp geometry (320x240 frames): header 28, legend 22, gap 4, 3 columns.
SHEET_TOP, SHEET_GAP = 28 + 22, 4
TEXT_BOX = (slice(0, 24), slice(0, 152))       # cells 0..2 x 0..18 (8x8 aligned) around the name text


def seed_range(text):
    a, b = text.split(":")
    return list(range(int(a), int(b)))


def decode_sheet(path, rows, width=320, height=240):
    """[(rgb uint8 RGB, labels uint8)] of a `semap synth --sheet` PNG."""
    sheet = cv2.imread(path, cv2.IMREAD_COLOR)[:, :, ::-1]
    key = (sheet[..., 0].astype(np.int32) << 16) | (sheet[..., 1].astype(np.int32) << 8) | sheet[..., 2]
    codes = np.array([(r << 16) | (g << 8) | b for r, g, b in PALETTE])
    order = np.argsort(codes)
    out = []
    for i in range(rows):
        y = SHEET_TOP + i * (height + SHEET_GAP)
        rgb = np.ascontiguousarray(sheet[y:y + height, 0:width])
        k = key[y:y + height, 2 * (width + SHEET_GAP):2 * (width + SHEET_GAP) + width]
        pos = np.minimum(np.searchsorted(codes[order], k), len(codes) - 1)
        lab = order[pos].astype(np.uint8)
        wrong = codes[lab] != k
        if wrong.any():
            raise ValueError(f"{path}: frame {i}: {int(wrong.sum())} label pixels are not palette colours")
        mask = np.zeros((height, width), np.uint8)
        mask[3:20, 3:146] = 255
        rgb = cv2.inpaint(rgb, mask, 3, cv2.INPAINT_TELEA)
        lab[TEXT_BOX] = 0
        out.append((rgb, lab))
    return out


def write_room(room_dir, frames, header, stems):
    tmp = room_dir + ".tmp"
    shutil.rmtree(tmp, ignore_errors=True)
    os.makedirs(os.path.join(tmp, "rgb"))
    os.makedirs(os.path.join(tmp, "labels"))
    with open(os.path.join(tmp, "rgb.txt"), "w") as fh:
        fh.write(f"# {header}\n# timestamp filename\n")
        for (rgb, lab), stem in zip(frames, stems):
            cv2.imwrite(os.path.join(tmp, "rgb", stem + ".png"), rgb[:, :, ::-1].copy(),
                        [cv2.IMWRITE_PNG_COMPRESSION, 1])
            cv2.imwrite(os.path.join(tmp, "labels", stem + ".png"), lab, [cv2.IMWRITE_PNG_COMPRESSION, 1])
            fh.write(f"{int(stem) / 30.0:.6f} rgb/{stem}.png\n")
    os.replace(tmp, room_dir)


def handheld_train_room(semap, out_dir, seed, frames, every):
    room = os.path.join(out_dir, f"seq_{seed}")
    if os.path.isdir(room):
        return room
    rows = frames // every
    sheet = os.path.join(out_dir, f".sheet_{seed}.png")
    subprocess.run([semap, "synth", "--sheet", sheet, "--seed", str(seed), "--frames", str(frames),
                    "--sheet-frames", str(rows)], check=True, stdout=subprocess.DEVNULL)
    decoded = decode_sheet(sheet, rows)
    write_room(room, decoded, f"semap synth seed {seed}: colour images, frames 0, {every}, ... of the "
               f"{frames}-frame handheld sequence, read from `semap synth --sheet` (make_data.py)",
               [f"{i * every:06d}" for i in range(rows)])
    os.remove(sheet)
    return room


def handheld_val_room(semap, out_dir, seed, frames, every):
    """A clean `semap synth --out` sequence, reduced to every K-th frame."""
    room = os.path.join(out_dir, f"seq_{seed}")
    if os.path.isdir(room):
        return room
    tmp = room + ".tmp"
    shutil.rmtree(tmp, ignore_errors=True)
    subprocess.run([semap, "synth", "--out", tmp, "--seed", str(seed), "--frames", str(frames),
                    "--threads", "2"], check=True, stdout=subprocess.DEVNULL)
    for sub in ("rgb", "depth", "labels"):
        for f in os.listdir(os.path.join(tmp, sub)):
            if int(os.path.splitext(f)[0]) % every:
                os.remove(os.path.join(tmp, sub, f))
    os.replace(tmp, room)
    return room


def cell_histogram(room_dirs):
    h = np.zeros(dataset.NUM_CLASSES, np.int64)
    frames = 0
    for room in room_dirs:
        lab_dir = os.path.join(room, "labels")
        for f in sorted(os.listdir(lab_dir)):
            lab = cv2.imread(os.path.join(lab_dir, f), cv2.IMREAD_UNCHANGED)
            if lab.shape != (dataset.HEIGHT, dataset.WIDTH):
                lab = cv2.resize(lab, (dataset.WIDTH, dataset.HEIGHT), interpolation=cv2.INTER_NEAREST)
            h += np.bincount(dataset.block_labels(lab).ravel(), minlength=dataset.NUM_CLASSES)
            frames += 1
    return frames, h


def main(argv=None):
    p = argparse.ArgumentParser(description="Generate the synthetic training data.")
    p.add_argument("--semap", required=True, help="the semap program")
    p.add_argument("--out", required=True)
    p.add_argument("--views-rooms", type=int, default=440)
    p.add_argument("--views-per-room", type=int, default=24)
    p.add_argument("--views-seed", type=int, default=2027)
    p.add_argument("--views-val-fraction", type=float, default=0.05)
    p.add_argument("--handheld-train", default="20000:20400", help="seed range A:B (B excluded)")
    p.add_argument("--handheld-val", default="30000:30020")
    p.add_argument("--handheld-frames", type=int, default=300, help="frames of each sequence")
    p.add_argument("--every", type=int, default=10, help="keep every K-th frame")
    p.add_argument("--val-frames", type=int, default=100,
                   help="frames rendered for each validation sequence (every K-th kept)")
    p.add_argument("--workers", type=int, default=2)
    args = p.parse_args(argv)
    train_seeds, val_seeds = seed_range(args.handheld_train), seed_range(args.handheld_val)
    bad = sorted(set(train_seeds + val_seeds) & seeds.RESERVED_SEEDS)
    if bad:
        sys.exit(f"make_data: reserved evaluation seeds requested: {bad}")
    if set(train_seeds) & set(val_seeds):
        sys.exit("make_data: a seed is in both the training and the validation range")
    os.makedirs(args.out, exist_ok=True)
    times = {}

    def log(msg):
        print(f"[{time.strftime('%H:%M:%S')}] {msg}", flush=True)

    views = os.path.join(args.out, "views")
    t = time.time()
    if not os.path.exists(os.path.join(views, "dataset.json")):
        log(f"random views: {args.views_rooms} rooms x {args.views_per_room}")
        subprocess.run([args.semap, "synth", "--training-set", "--out", views, "--rooms", str(args.views_rooms),
                        "--views", str(args.views_per_room), "--seed", str(args.views_seed),
                        "--val-fraction", str(args.views_val_fraction), "--threads", "2"], check=True)
    times["views_s"] = round(time.time() - t, 1)

    hh = os.path.join(args.out, "handheld")
    os.makedirs(os.path.join(hh, "train"), exist_ok=True)
    os.makedirs(os.path.join(hh, "val"), exist_ok=True)
    t = time.time()
    log(f"handheld validation: {len(val_seeds)} sequences")
    for s in val_seeds:
        handheld_val_room(args.semap, os.path.join(hh, "val"), s, args.val_frames, args.every)
    times["handheld_val_s"] = round(time.time() - t, 1)
    t = time.time()
    log(f"handheld training: {len(train_seeds)} sequences, {args.handheld_frames // args.every} frames each")
    done = [0]

    def one(s):
        r = handheld_train_room(args.semap, os.path.join(hh, "train"), s, args.handheld_frames, args.every)
        done[0] += 1
        if done[0] % 20 == 0:
            log(f"  {done[0]}/{len(train_seeds)} sequences ({time.time() - t:.0f} s)")
        return r
    with ThreadPoolExecutor(args.workers) as ex:
        list(ex.map(one, train_seeds))
    times["handheld_train_s"] = round(time.time() - t, 1)

    # Manifest: every room, its seed, the class histogram of the training cells.
    log("manifest and class histogram")
    manifest = {"command": "/usr/bin/python3 tools/train/make_data.py " + " ".join(argv or sys.argv[1:]),
                "reserved_seeds": sorted(seeds.RESERVED_SEEDS), "times": times, "splits": {}}
    seen = {}
    for split in ("train", "val"):
        entry = {}
        for source, root in (("views", views), ("handheld", hh)):
            d = os.path.join(root, split)
            rooms = sorted(os.path.join(d, r) for r in os.listdir(d) if not r.startswith("."))
            rooms = [r for r in rooms if os.path.isdir(os.path.join(r, "labels")) and not r.endswith(".tmp")]
            found = seeds.check_rooms(rooms, split)
            for r, (_, s) in found.items():
                if s in seen and seen[s] != split:
                    sys.exit(f"make_data: seed {s} is in both splits")
                seen[s] = split
            frames, h = cell_histogram(rooms)
            known = max(1, int(h[1:].sum()))
            entry[source] = {"rooms": len(rooms), "frames": frames,
                             "cells": {CLASS_NAMES[c]: int(h[c]) for c in range(dataset.NUM_CLASSES)},
                             "cell_fraction": {CLASS_NAMES[c]: round(float(h[c]) / known, 5)
                                               for c in range(1, dataset.NUM_CLASSES)},
                             "seeds": {os.path.basename(r): str(s) for r, (_, s) in found.items()}}
            log(f"{split}/{source}: {len(rooms)} rooms, {frames} frames, cell fraction " +
                " ".join(f"{k} {v:.3f}" for k, v in entry[source]["cell_fraction"].items()))
        manifest["splits"][split] = entry
    with open(os.path.join(args.out, "manifest.json.tmp"), "w") as fh:
        json.dump(manifest, fh, indent=1)
    os.replace(os.path.join(args.out, "manifest.json.tmp"), os.path.join(args.out, "manifest.json"))
    log(f"done: {json.dumps(times)}")


if __name__ == "__main__":
    main()
