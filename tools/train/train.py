"""Trains the Low-Res Net on a folder of labelled rooms (see dataset.py for the layout).

  /usr/bin/python3 tools/train/train.py --data DIR --out RUN_DIR [--arch small] [--epochs E]

Writes RUN_DIR/lowres_net.pt (weights + architecture + arguments) and
RUN_DIR/training_log.txt. CPU training; deterministic for a given seed, data and
thread count. Export with export_onnx.py, measure with evaluate.py.
"""
import argparse
import os

# On a shared, busy CPU, spinning OpenMP workers cost 4x in speed (measured: 5.3 s vs
# 1.2 s per 8-frame training step with another build on the 2 cores); sleep instead.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
import json
import math
import random
import sys
import time

import numpy as np
import torch
import torch.nn.functional as F

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dataset  # noqa: E402
import lowres_net  # noqa: E402
from metrics import Confusion  # noqa: E402


def parse_args(argv):
    p = argparse.ArgumentParser(description="Train the Low-Res Net.")
    p.add_argument("--data", required=True, help="folder with train/ and val/ room folders")
    p.add_argument("--out", required=True, help="run folder for the checkpoint and the log")
    p.add_argument("--arch", default="small", choices=sorted(lowres_net.ARCHITECTURES))
    p.add_argument("--epochs", type=int, default=10)
    p.add_argument("--batch", type=int, default=8)
    p.add_argument("--lr", type=float, default=2e-3, help="peak AdamW learning rate")
    p.add_argument("--weight-decay", type=float, default=1e-4)
    p.add_argument("--warmup", type=float, default=0.3, help="epochs of linear warm-up")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--train-limit", type=int, default=0, help="use at most N training frames")
    p.add_argument("--val-limit", type=int, default=300, help="validation frames per epoch")
    p.add_argument("--cache", default="", help="folder for decoded .npy caches")
    p.add_argument("--init", default="", help="start from this checkpoint (fine-tuning)")
    return p.parse_args(argv)


def seed_everything(seed):
    random.seed(seed)
    np.random.seed(seed)
    torch.manual_seed(seed)
    torch.use_deterministic_algorithms(True)


def augment(rgb_u8, blocks, rng):
    """Random horizontal flip and colour jitter; returns (normalised input, targets)."""
    x = torch.as_tensor(np.ascontiguousarray(rgb_u8)).permute(0, 3, 1, 2).contiguous().float().div_(255.0)
    y = torch.as_tensor(np.ascontiguousarray(blocks)).long()
    n = x.shape[0]
    flip = torch.as_tensor(rng.random(n) < 0.5)
    x[flip] = x[flip].flip(-1)
    y[flip] = y[flip].flip(-1)
    # Brightness, contrast and saturation, each in [0.75, 1.25].
    b, c, s = (torch.as_tensor(rng.uniform(0.75, 1.25, n), dtype=torch.float32).view(n, 1, 1, 1)
               for _ in range(3))
    x = x * b
    mean = x.mean(dim=(1, 2, 3), keepdim=True)
    x = (x - mean) * c + mean
    grey = x.mean(dim=1, keepdim=True)
    x = ((x - grey) * s + grey).clamp_(0, 1)
    m = torch.tensor(lowres_net.MEAN).view(1, 3, 1, 1)
    sd = torch.tensor(lowres_net.STD).view(1, 3, 1, 1)
    return (x - m) / sd, y


@torch.no_grad()
def validate(model, split, batch=16):
    model.eval()
    conf = Confusion()
    for i in range(0, len(split), batch):
        x = lowres_net.normalise(np.asarray(split.rgb[i:i + batch]))
        pred = model.logits(x).argmax(dim=1).numpy()
        conf.add(split.blocks[i:i + batch], pred)
    model.train()
    return conf.summary()


def main(argv=None):
    args = parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    torch.set_num_threads(args.threads)
    seed_everything(args.seed)
    log_file = open(os.path.join(args.out, "training_log.txt"), "w")

    def log(msg):
        line = f"[{time.strftime('%H:%M:%S')}] {msg}"
        print(line, flush=True)
        log_file.write(line + "\n")
        log_file.flush()

    log("command: /usr/bin/python3 tools/train/train.py " + " ".join(argv or sys.argv[1:]))
    log(f"torch {torch.__version__}, threads {args.threads}")
    t0 = time.time()
    cache = args.cache or None
    train = dataset.Split(os.path.join(args.data, "train"), cache, keep_full_labels=False,
                          limit=args.train_limit or None)
    val = dataset.Split(os.path.join(args.data, "val"), cache, keep_full_labels=False,
                        limit=args.val_limit or None)
    log(f"data: {len(train)} training frames, {len(val)} validation frames "
        f"(loaded in {time.time() - t0:.1f} s)")
    hist = np.bincount(train.blocks.ravel(), minlength=dataset.NUM_CLASSES)
    log("training cell histogram: " + json.dumps(
        {n: int(c) for n, c in zip(__import__("metrics").CLASS_NAMES, hist)}))

    model = lowres_net.build(args.arch)
    if args.init:
        model.load_state_dict(torch.load(args.init)["state_dict"])
    log(f"arch {args.arch} {lowres_net.ARCHITECTURES[args.arch]}, "
        f"{sum(p.numel() for p in model.parameters())} parameters")
    decay = [p for n, p in model.named_parameters() if p.ndim > 1]
    no_decay = [p for n, p in model.named_parameters() if p.ndim <= 1]
    opt = torch.optim.AdamW([{"params": decay, "weight_decay": args.weight_decay},
                             {"params": no_decay, "weight_decay": 0.0}], lr=args.lr)
    steps_per_epoch = len(train) // args.batch
    total = steps_per_epoch * args.epochs
    warm = max(1, int(args.warmup * steps_per_epoch))

    def lr_at(step):  # linear warm-up, then cosine decay to 1% of the peak
        if step < warm:
            return args.lr * (step + 1) / warm
        t = (step - warm) / max(1, total - warm)
        return args.lr * (0.01 + 0.99 * 0.5 * (1 + math.cos(math.pi * t)))

    rng = np.random.default_rng(args.seed)
    step = 0
    history = []
    for epoch in range(args.epochs):
        te = time.time()
        order = rng.permutation(len(train))
        running, seen = 0.0, 0
        for b in range(steps_per_epoch):
            idx = np.sort(order[b * args.batch:(b + 1) * args.batch])
            x, y = augment(train.rgb[idx], train.blocks[idx], rng)
            for g in opt.param_groups:
                g["lr"] = lr_at(step)
            loss = F.cross_entropy(model.logits(x), y, ignore_index=0)
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()
            step += 1
            running += loss.item() * len(idx)
            seen += len(idx)
            if (b + 1) % 50 == 0:
                log(f"epoch {epoch + 1} step {b + 1}/{steps_per_epoch} loss {running / seen:.4f} "
                    f"lr {lr_at(step):.2e} ({(time.time() - te) / (b + 1):.2f} s/step)")
        v = validate(model, val)
        history.append({"epoch": epoch + 1, "loss": running / max(1, seen),
                        "val_pixel_acc": v["pixel_acc"], "val_class_acc": v["class_acc"],
                        "val_miou": v["miou"]})
        log(f"epoch {epoch + 1}/{args.epochs} done in {time.time() - te:.0f} s: train loss "
            f"{running / max(1, seen):.4f}, val@40x30 pixel {v['pixel_acc']:.4f} class "
            f"{v['class_acc']:.4f} mIoU {v['miou']:.4f}")
        torch.save({"arch": args.arch, "state_dict": model.state_dict(), "args": vars(args),
                    "epoch": epoch + 1, "history": history},
                   os.path.join(args.out, "lowres_net.pt"))
    log(f"finished in {(time.time() - t0) / 60:.1f} min")


if __name__ == "__main__":
    main()
