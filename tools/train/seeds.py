"""Which synthetic room a training folder shows, and the seeds no training frame may come from.

Evaluation rooms are `semap synth --out D --seed S` sequences; their room is generated from
the seed S itself. A training or validation frame must never show such a room, so the
training code reads the seed of every room folder it loads and refuses RESERVED seeds:

  * a sequence folder (`semap synth --out`, or make_data.py's samples of one) names its seed
    in the first line of rgb.txt: "# semap synth seed S: ...";
  * a `semap synth --training-set` room folder DIR/SPLIT/room_NNNN has its own room seed
    hash(seed, 0x200f, NNNN) (engine/io/synth_source.cpp), seed from DIR/dataset.json;
  * anything else (a user's own real data) has no synthetic seed (None).

A synthetic folder whose seed cannot be told is an error, not a pass.
"""
import json
import os
import re

# Seeds of the evaluation rooms (benchmarks, RESULTS, issue #12). Keep in step with the model card.
RESERVED_SEEDS = frozenset([101, 102, 103] + list(range(7001, 7021)))

MASK = (1 << 64) - 1


def mix64(x):
    """splitmix64 finaliser, as engine/io/synth_random.hpp."""
    x = (x + 0x9E3779B97F4A7C15) & MASK
    x = ((x ^ (x >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    x = ((x ^ (x >> 27)) * 0x94D049BB133111EB) & MASK
    return x ^ (x >> 31)


def synth_hash(a, b, c=None):
    """synth::hash(a, b) and synth::hash(a, b, c) of engine/io/synth_random.hpp."""
    h = mix64((a & MASK) ^ mix64(b & MASK))
    return h if c is None else mix64(h ^ mix64(c & MASK))


def training_room_seed(set_seed, room_index):
    """The room seed of room_NNNN in `semap synth --training-set --seed set_seed`."""
    return synth_hash(set_seed, 0x200F, room_index)


class SeedError(ValueError):
    pass


def room_seed(room_dir):
    """(kind, seed) of a room folder: ("sequence", S), ("training-set", S) or ("real", None)."""
    rgb_txt = os.path.join(room_dir, "rgb.txt")
    first = ""
    if os.path.exists(rgb_txt):
        with open(rgb_txt) as fh:
            first = fh.readline()
    if "semap synth" not in first:
        return "real", None
    m = re.search(r"semap synth seed (\d+)\b", first)
    if m:
        return "sequence", int(m.group(1))
    m = re.search(r"semap synth training room room_(\d+)\b", first)
    if m:
        meta = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(room_dir))), "dataset.json")
        if os.path.exists(meta):
            with open(meta) as fh:
                d = json.load(fh)
            if d.get("generator") == "semap synth --training-set" and "seed" in d:
                return "training-set", training_room_seed(int(d["seed"]), int(m.group(1)))
    raise SeedError(f"{room_dir}: a semap synth folder whose room seed cannot be told "
                    f"(rgb.txt: {first.strip()!r}); refusing it")


def check_rooms(room_dirs, what="training"):
    """Seeds of room_dirs; raises SeedError if any is reserved. Returns {room_dir: (kind, seed)}."""
    out = {}
    bad = []
    for d in room_dirs:
        kind, seed = room_seed(d)
        if seed is not None and seed in RESERVED_SEEDS:
            bad.append(f"{d} (seed {seed})")
        out[d] = (kind, seed)
    if bad:
        raise SeedError(f"{what} data shows evaluation rooms (reserved seeds "
                        f"{sorted(RESERVED_SEEDS)}): " + ", ".join(bad))
    return out
