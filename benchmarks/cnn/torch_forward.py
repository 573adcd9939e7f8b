#!/usr/bin/python3
"""Forward milliseconds of the Low-Res Net in PyTorch on the CPU: the figure a CPU-only user
would compare the Vulkan engine against (benchmarks/cnn/cnn_bench.cpp measures the engine and
OpenCV dnn in one run; run this right after it on the same machine).

    /usr/bin/python3 benchmarks/cnn/torch_forward.py [--arch small] [--threads 2] [--runs 30]

The architecture comes from tools/train/lowres_net.py; weights are its initialisation (the
cost does not depend on their values). Batch 1, 3x240x320, eval mode, no autograd.
"""
import argparse
import os
import statistics
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "train"))

import torch  # noqa: E402

import lowres_net  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--arch", default="small", choices=sorted(lowres_net.ARCHITECTURES))
    ap.add_argument("--threads", type=int, default=2, help="intra-op threads (the machine has 2 cores)")
    ap.add_argument("--runs", type=int, default=30)
    ap.add_argument("--warmup", type=int, default=3)
    args = ap.parse_args()

    torch.set_num_threads(args.threads)
    torch.manual_seed(0)
    model = lowres_net.build(args.arch).eval()
    x = torch.randn(1, 3, 240, 320)
    times = []
    with torch.inference_mode():
        for i in range(args.warmup + args.runs):
            t0 = time.perf_counter()
            y = model(x)
            dt = (time.perf_counter() - t0) * 1e3
            if i >= args.warmup:
                times.append(dt)
    assert tuple(y.shape) == (1, 14, 30, 40), y.shape
    print(f"torch {torch.__version__} {args.arch}: forward {statistics.median(times):.1f} ms median "
          f"(min {min(times):.1f}, {args.runs} runs, {args.threads} threads)")


if __name__ == "__main__":
    main()
