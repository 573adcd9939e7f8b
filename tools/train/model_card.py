"""Writes the model card (engine/cnn/models/lowres_net.json) of an exported model.

  /usr/bin/python3 tools/train/model_card.py --checkpoint RUN/lowres_net.pt \
      --model engine/cnn/models/lowres_net.onnx --metrics METRICS.json \
      --dataset-command "semap synth ..." --out engine/cnn/models/lowres_net.json

Collects the architecture, parameter count, FLOPs per frame (from the ONNX graph),
file size, training arguments and per-epoch history (from the checkpoint), the
dataset command and the frame-wise metrics on held-out rooms (from evaluate.py).
"""
import argparse
import hashlib
import json
import os
import sys

import onnx
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import flops  # noqa: E402
import lowres_net  # noqa: E402
import onnx_check  # noqa: E402
import seeds  # noqa: E402


def main(argv=None):
    p = argparse.ArgumentParser(description="Write the model card of an exported Low-Res Net.")
    p.add_argument("--checkpoint", required=True)
    p.add_argument("--model", required=True)
    p.add_argument("--metrics", required=True, help="evaluate.py --json output")
    p.add_argument("--dataset-command", required=True)
    p.add_argument("--manifest", default="", help="make_data.py's manifest.json (rooms, seeds, histogram)")
    p.add_argument("--extra", default="", help="JSON object merged into the card")
    p.add_argument("--out", required=True)
    args = p.parse_args(argv)
    ck = torch.load(args.checkpoint, map_location="cpu")
    m = onnx.load(args.model)
    f = flops.count(m)
    with open(args.metrics) as fh:
        metrics = json.load(fh)
    targs = ck["args"]

    def flag(k, v):
        name = "--" + k.replace("_", "-")
        if isinstance(v, bool):
            return [name] if v else []
        if isinstance(v, (list, tuple)):
            return [f"{name} {x}" for x in v]
        return [f"{name} {v}"]
    skip = ("resume", "stop_after", "log_every", "checkpoint_minutes", "epochs_before_resume")
    train_cmd = ("/usr/bin/python3 tools/train/train.py " +
                 " ".join(x for k, v in targs.items() if k not in skip
                          and (v not in ("", None, 0, False, []) or k in ("seed",)) for x in flag(k, v)))
    with open(args.model, "rb") as fh:
        digest = hashlib.sha256(fh.read()).hexdigest()

    def brief(r):
        return {k: r[k] for k in ("pixel_acc", "class_acc", "miou", "cells")} | \
            {"per_class": r["per_class"]}
    card = {
        "file": os.path.basename(args.model),
        "sha256": digest,
        "bytes": os.path.getsize(args.model),
        "input": {"name": "rgb", "shape": [1, 3, 240, 320], "layout": "NCHW float32",
                  "normalisation": "(RGB/255 - mean) / std",
                  "mean": list(lowres_net.MEAN), "std": list(lowres_net.STD)},
        "output": {"name": "prob", "shape": [1, 14, 30, 40],
                   "meaning": "softmax class probabilities, class 0 = unknown (never trained), "
                              "1..13 as DESIGN.md"},
        "architecture": {"name": ck["arch"], **{k: list(v) if isinstance(v, tuple) else v
                                                for k, v in lowres_net.ARCHITECTURES[ck["arch"]].items()},
                         "description": "ResNet encoder: 7x7 s2 conv + 3x3 s2 max pool, basic blocks "
                                        "at 1/4, 1/8, 1/16; FCN decoder: ConvTranspose 4x4 s2 of the "
                                        "1/16 features added to the 1/8 features, 1x1 score conv, plus "
                                        "ConvTranspose 4x4 s2 of the 1/16 scores; softmax",
                         "ops": onnx_check.op_counts(args.model)},
        "parameters": flops.parameters(m),
        "flops_per_frame": {"conv": f["conv"], "elementwise": f["elementwise"], "total": f["total"],
                            "note": "multiply-add = 2 FLOPs; conv includes ConvTranspose and biases"},
        "training": {"command": train_cmd, "arguments": targs, "epochs": ck["epoch"],
                     "history": ck["history"], "device": "CPU (torch %s)" % torch.__version__},
        "dataset": {"command": args.dataset_command,
                    "reserved_seeds": sorted(seeds.RESERVED_SEEDS),
                    "reserved_seeds_note": "evaluation rooms (semap synth --seed S): no training or "
                                           "validation frame comes from them; train.py refuses them"},
        "metrics_val": {"frames": metrics["frames"], "data": metrics["data"],
                        "evaluated_with": "OpenCV dnn on this ONNX file (tools/train/evaluate.py)",
                        "at_40x30": brief(metrics["at_40x30"]),
                        "at_320x240": brief(metrics["at_320x240"])},
    }
    if args.manifest:
        with open(args.manifest) as fh:
            man = json.load(fh)
        card["dataset"]["generation_times_s"] = man.get("times")
        card["dataset"]["splits"] = {sp: {src: {k: v for k, v in e.items() if k != "seeds"}
                                          for src, e in d.items()} for sp, d in man["splits"].items()}
    if args.extra:
        card.update(json.loads(args.extra))
    with open(args.out, "w") as fh:
        json.dump(card, fh, indent=2)
        fh.write("\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
