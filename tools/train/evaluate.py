"""Frame-wise accuracy of a Low-Res Net on held-out rooms.

  /usr/bin/python3 tools/train/evaluate.py --data DIR/val --model MODEL.onnx [--json OUT]
  /usr/bin/python3 tools/train/evaluate.py --data DIR/val --checkpoint RUN/lowres_net.pt

An ONNX model runs under OpenCV's dnn (an importer independent of torch, so this
measures the shipped file itself); a checkpoint runs under torch. Metrics (see
metrics.py), with ground-truth unknown (0) ignored:
  at_40x30:   argmax per cell vs the 8x8 block majority labels (dataset.block_labels)
  at_320x240: argmax upsampled nearest x8 vs the full-resolution labels
"""
import argparse
import os

# On a shared, busy CPU, spinning OpenMP workers cost 4x in speed (measured: 5.3 s vs
# 1.2 s per 8-frame training step with another build on the 2 cores); sleep instead.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
import json
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dataset  # noqa: E402
from metrics import Confusion, upsample_nearest  # noqa: E402


def onnx_predictor(path):
    import cv2
    import torch  # only for the shared normalisation
    import lowres_net
    net = cv2.dnn.readNetFromONNX(path)

    def predict(rgb_u8):
        out = []
        for frame in rgb_u8:
            net.setInput(lowres_net.normalise(frame[None]).numpy())
            out.append(net.forward()[0].argmax(0))
        return np.stack(out)
    del torch
    return predict


def torch_predictor(path):
    import torch
    import lowres_net
    ck = torch.load(path, map_location="cpu")
    model = lowres_net.build(ck["arch"])
    model.load_state_dict(ck["state_dict"])
    model.eval()

    def predict(rgb_u8):
        with torch.no_grad():
            return model.logits(lowres_net.normalise(rgb_u8)).argmax(1).numpy()
    return predict


def evaluate(split, predict, batch=8):
    low, full = Confusion(), Confusion()
    for i in range(0, len(split), batch):
        pred = predict(np.asarray(split.rgb[i:i + batch]))
        low.add(split.blocks[i:i + batch], pred)
        for k in range(pred.shape[0]):
            full.add(split.labels[i + k], upsample_nearest(pred[k], dataset.BLOCK))
    return {"frames": len(split), "at_40x30": low.summary(), "at_320x240": full.summary()}


def main(argv=None):
    p = argparse.ArgumentParser(description="Evaluate the Low-Res Net on held-out rooms.")
    p.add_argument("--data", required=True, help="a split folder of rooms (e.g. DIR/val)")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--model", help="ONNX file (run with OpenCV dnn)")
    g.add_argument("--checkpoint", help="torch checkpoint from train.py")
    p.add_argument("--cache", default="")
    p.add_argument("--limit", type=int, default=0, help="evaluate at most N frames")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--json", default="", help="write the metrics here")
    args = p.parse_args(argv)
    import cv2
    import torch
    cv2.setNumThreads(args.threads)
    torch.set_num_threads(args.threads)
    split = dataset.Split(args.data, args.cache or None, limit=args.limit or None)
    predict = onnx_predictor(args.model) if args.model else torch_predictor(args.checkpoint)
    t = time.time()
    result = evaluate(split, predict)
    result["seconds"] = time.time() - t
    result["model"] = args.model or args.checkpoint
    result["data"] = args.data
    for k in ("at_40x30", "at_320x240"):
        r = result[k]
        print(f"{k}: pixel acc {r['pixel_acc']:.4f}  class avg {r['class_acc']:.4f}  "
              f"mIoU {r['miou']:.4f}  ({r['cells']} labelled cells, {len(split)} frames)")
    for name, c in result["at_40x30"]["per_class"].items():
        print(f"  {name:10s} acc {c['acc']:.3f} IoU {c['iou']:.3f} ({c['count']} cells)")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=2)
    return result


if __name__ == "__main__":
    main()
