"""Trains the Low-Res Net on folders of labelled rooms (see dataset.py for the layout).

  /usr/bin/python3 tools/train/train.py --data DIR [--data DIR2 ...] --out RUN_DIR [--arch small]
  /usr/bin/python3 tools/train/train.py --out RUN_DIR --resume        # continue an interrupted run

Each --data folder holds train/ and val/ room folders; their frames are pooled. Rooms whose
synthetic seed is a reserved evaluation seed are refused (seeds.py).

Training: AdamW, linear warm-up then cosine decay (per step); cross-entropy on the 40x30
cells, class 0 ignored, class-balanced by median-frequency weights computed on the training
cells (w_c = median_c(f) / f_c over the classes present, clipped to --weight-clip; logged).
Augmentation keeps the cell labels right: random scale (labels resized nearest, cells
recomputed as 8x8 majorities of the scaled labels), a random crop of --crop W,H (multiples
of 16, offsets on the 8-pixel grid; the network is fully convolutional), horizontal flip,
colour / white balance / exposure (gamma) jitter, Gaussian blur and sensor noise.
Validation at the full 320x240, per data source (random views, handheld frames, real).

Resumable: RUN_DIR/checkpoint.pt (model, optimiser, step, epoch, RNG state, history) is
written atomically (temporary file + rename) every --checkpoint-minutes, at each epoch's end
and on SIGTERM/SIGINT; --resume continues from it exactly (the data order and augmentation
of a step are functions of (seed, epoch, step), so an interrupted run ends with the same
weights as an uninterrupted one). RUN_DIR/lowres_net.pt is the exportable model (weights,
architecture, arguments, history; export_onnx.py / evaluate.py / model_card.py read it),
RUN_DIR/training_log.txt the log. Deterministic for a given seed, data and thread count.
"""
import argparse
import os

# On a shared, busy CPU, spinning OpenMP workers cost 4x in speed (measured: 5.3 s vs
# 1.2 s per 8-frame training step with another build on the 2 cores); sleep instead.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
import json
import math
import random
import signal
import sys
import time

import cv2
import numpy as np
import torch
import torch.nn.functional as F

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dataset  # noqa: E402
import lowres_net  # noqa: E402
from metrics import CLASS_NAMES, Confusion  # noqa: E402

cv2.setNumThreads(1)


def parse_args(argv):
    p = argparse.ArgumentParser(description="Train the Low-Res Net.")
    p.add_argument("--data", action="append", default=[],
                   help="folder with train/ and val/ room folders (repeat to pool several)")
    p.add_argument("--out", required=True, help="run folder for the checkpoint and the log")
    p.add_argument("--resume", action="store_true",
                   help="continue OUT/checkpoint.pt with its own arguments (others are ignored)")
    p.add_argument("--arch", default="small", choices=sorted(lowres_net.ARCHITECTURES))
    p.add_argument("--epochs", type=float, default=None,
                   help="may be fractional (default 10); with --resume: extend (or shorten) the "
                        "schedule of the run, the cosine decay recomputed for the new length")
    p.add_argument("--batch", type=int, default=8)
    p.add_argument("--crop", default="320,240",
                   help="training crop W,H in pixels (multiples of 16; 320,240 = whole frames)")
    p.add_argument("--scale", default="1,1", help="random scale range LO,HI before the crop")
    p.add_argument("--lr", type=float, default=2e-3, help="peak AdamW learning rate")
    p.add_argument("--weight-decay", type=float, default=1e-4)
    p.add_argument("--warmup", type=float, default=0.3, help="epochs of linear warm-up")
    p.add_argument("--balance", choices=("median", "none"), default="median",
                   help="class weights of the loss: median-frequency or none")
    p.add_argument("--weight-clip", default="0.2,5", help="LO,HI range of the class weights")
    p.add_argument("--balance-power", type=float, default=1.0,
                   help="weights (median(f) / f_c) ** P before clipping: 1 = median-frequency, "
                        "0.5 = softer (less pull from frequent classes such as floor to rarer look-alikes)")
    p.add_argument("--jitter", type=float, default=1.0, help="strength of the photometric augmentation (0 = off)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--train-limit", type=int, default=0, help="use at most N training frames per --data")
    p.add_argument("--val-limit", type=int, default=0, help="validation frames per --data (0 = all)")
    p.add_argument("--val-every", type=int, default=0, help="validate every N steps too (0: per epoch only)")
    p.add_argument("--log-every", type=int, default=25, help="progress line every N steps")
    p.add_argument("--checkpoint-minutes", type=float, default=5.0)
    p.add_argument("--stop-after", type=int, default=0,
                   help="checkpoint and stop after this many steps in total (tests an interruption)")
    p.add_argument("--cache", default="", help="folder for decoded .npy caches")
    p.add_argument("--init", default="", help="start from this checkpoint's weights (fine-tuning)")
    a = p.parse_args(argv)
    if not a.resume and not a.data:
        p.error("--data is required (or --resume)")
    if not a.resume and a.epochs is None:
        a.epochs = 10.0
    return a


def pair(text, cast=float):
    a, b = (cast(v) for v in text.split(","))
    return a, b


def class_weights(blocks, clip=(0.2, 5.0), num_classes=dataset.NUM_CLASSES, power=1.0):
    """Median-frequency balancing on training cells: w_c = (median(f) / f_c) ** power for the
    classes present (f_c = cells of class c / known cells), clipped; 0 for class 0 and absent
    classes. power 1 is plain median-frequency balancing."""
    hist = np.bincount(np.asarray(blocks).ravel(), minlength=num_classes).astype(np.float64)
    hist[0] = 0
    w = np.zeros(num_classes)
    present = hist > 0
    if present.any():
        f = hist / hist.sum()
        w[present] = np.clip((np.median(f[present]) / f[present]) ** power, clip[0], clip[1])
    return w, hist.astype(np.int64)


def lr_at(step, total, warm, peak):
    """Linear warm-up, then cosine decay to 1% of the peak."""
    if step < warm:
        return peak * (step + 1) / warm
    t = min(1.0, (step - warm) / max(1, total - warm))
    return peak * (0.01 + 0.99 * 0.5 * (1 + math.cos(math.pi * t)))


def augment_one(rgb, labels, blocks, rng, crop, scale, jitter):
    """One frame -> (float RGB [H,W,3] in 0..1, cells [H/8, W/8]) with the labels kept right."""
    cw, ch = crop
    s = rng.uniform(*scale) if scale[1] > scale[0] else scale[0]
    if labels is not None and abs(s - 1.0) > 1e-3:
        w = max(cw, int(round(dataset.WIDTH * s / 8)) * 8)
        h = max(ch, int(round(dataset.HEIGHT * s / 8)) * 8)
        rgb = cv2.resize(rgb, (w, h), interpolation=cv2.INTER_AREA if s < 1 else cv2.INTER_LINEAR)
        labels = cv2.resize(labels, (w, h), interpolation=cv2.INTER_NEAREST)
        blocks = None
    h, w = rgb.shape[:2]
    x0 = 8 * int(rng.integers(0, (w - cw) // 8 + 1))
    y0 = 8 * int(rng.integers(0, (h - ch) // 8 + 1))
    rgb = rgb[y0:y0 + ch, x0:x0 + cw]
    if blocks is None:
        cells = dataset.block_labels(np.ascontiguousarray(labels[y0:y0 + ch, x0:x0 + cw]))
    else:
        cells = blocks[y0 // 8:(y0 + ch) // 8, x0 // 8:(x0 + cw) // 8]
    if rng.random() < 0.5:
        rgb, cells = rgb[:, ::-1], cells[:, ::-1]
    x = np.ascontiguousarray(rgb, dtype=np.float32) * (1.0 / 255.0)
    if jitter > 0:
        if rng.random() < 0.25 * jitter:                     # defocus / motion softness
            x = cv2.GaussianBlur(x, (0, 0), rng.uniform(0.4, 1.4))
        x = x ** rng.uniform(1 - 0.3 * jitter, 1 + 0.4 * jitter)          # exposure curve
        x = x * rng.uniform(1 - 0.25 * jitter, 1 + 0.25 * jitter)        # brightness
        x = x * rng.uniform(1 - 0.08 * jitter, 1 + 0.08 * jitter, 3).astype(np.float32)  # white balance
        m = x.mean()
        x = (x - m) * rng.uniform(1 - 0.25 * jitter, 1 + 0.25 * jitter) + m          # contrast
        g = x.mean(axis=2, keepdims=True)
        x = (x - g) * rng.uniform(1 - 0.3 * jitter, 1 + 0.3 * jitter) + g             # saturation
        if rng.random() < 0.5 * jitter:                       # sensor noise
            x = x + rng.normal(0, rng.uniform(0.005, 0.03), x.shape).astype(np.float32)
        x = np.clip(x, 0, 1)
    return x.astype(np.float32, copy=False), np.ascontiguousarray(cells)


def make_batch(frames, idx, rng, crop, scale, jitter):
    xs, ys = [], []
    for i in idx:
        rgb, labels = frames.frame(int(i))
        s, j = frames.locate(int(i))
        x, y = augment_one(rgb, labels, s.blocks[j], rng, crop, scale, jitter)
        xs.append(x)
        ys.append(y)
    x = torch.from_numpy(np.stack(xs)).permute(0, 3, 1, 2).contiguous()
    m = torch.tensor(lowres_net.MEAN).view(1, 3, 1, 1)
    sd = torch.tensor(lowres_net.STD).view(1, 3, 1, 1)
    return (x - m) / sd, torch.from_numpy(np.stack(ys).astype(np.int64))


@torch.no_grad()
def validate(model, frames, batch=16):
    """Per source (and "all"): metrics at 40x30 on full 320x240 frames."""
    model.eval()
    conf = {}
    for i in range(0, len(frames), batch):
        idx = np.arange(i, min(len(frames), i + batch))
        x = lowres_net.normalise(frames.rgb(idx))
        pred = model.logits(x).argmax(dim=1).numpy()
        for k, j in enumerate(idx):
            for key in ("all", frames.source[j]):
                conf.setdefault(key, Confusion()).add(frames.blocks[j], pred[k])
    model.train()
    return {k: c.summary() for k, c in conf.items()}


def atomic_save(obj, path):
    tmp = path + ".tmp"
    torch.save(obj, tmp)
    os.replace(tmp, path)


def load_splits(args, split, limit):
    out = []
    for d in args.data:
        path = os.path.join(d, split)
        if split == "val" and not os.path.isdir(path):
            continue
        out.append(dataset.Split(path, args.cache or None, keep_full_labels=(split == "train"),
                                 limit=limit or None))
    return dataset.Frames(out) if out else None


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    args = parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    ck_path = os.path.join(args.out, "checkpoint.pt")
    state = None
    if args.resume:
        if not os.path.exists(ck_path):
            sys.exit(f"train: --resume: no {ck_path}")
        state = torch.load(ck_path, map_location="cpu")
        control = {k: getattr(args, k) for k in ("threads", "stop_after", "checkpoint_minutes", "log_every")}
        if args.epochs is not None and args.epochs != state["args"]["epochs"]:
            control["epochs"] = args.epochs
            control["epochs_before_resume"] = state["args"].get("epochs_before_resume", []) + \
                [[state["step"], state["args"]["epochs"]]]
        args = argparse.Namespace(**{**state["args"], **control, "resume": True})
    torch.set_num_threads(args.threads)
    torch.use_deterministic_algorithms(True)
    log_file = open(os.path.join(args.out, "training_log.txt"), "a" if state else "w")

    def log(msg):
        line = f"[{time.strftime('%Y-%m-%d %H:%M:%S')}] {msg}"
        print(line, flush=True)
        log_file.write(line + "\n")
        log_file.flush()

    log("command: /usr/bin/python3 tools/train/train.py " + " ".join(argv))
    if state:
        log(f"resuming {ck_path} at step {state['step']} (epoch {state['epoch']}) with its arguments")
        if args.epochs != state["args"]["epochs"]:
            log(f"schedule changed at step {state['step']}: --epochs {state['args']['epochs']} -> {args.epochs}")
    log(f"torch {torch.__version__}, threads {args.threads}")
    t0 = time.time()
    train = load_splits(args, "train", args.train_limit)
    val = load_splits(args, "val", args.val_limit)
    kinds = {}
    for k, s in train.seeds:
        kinds.setdefault(k, set()).add(s)
    log(f"data: {len(train)} training frames from {len(train.rooms)} rooms "
        f"({', '.join(f'{k}: {int((train.source == n).sum())} frames' for k, n in (('random views', 'views'), ('handheld', 'handheld'), ('real', 'real')) if (train.source == n).any())}), "
        f"{len(val) if val else 0} validation frames from {len(val.rooms) if val else 0} rooms "
        f"(loaded in {time.time() - t0:.1f} s); no reserved seed among them")
    if val:
        overlap = {s for _, s in train.seeds if s is not None} & {s for _, s in val.seeds if s is not None}
        if overlap:
            sys.exit(f"train: rooms with seeds {sorted(overlap)[:10]} are in both train and val")
    clip = pair(args.weight_clip)
    weights, hist = class_weights(train.blocks, clip, power=getattr(args, "balance_power", 1.0))
    if args.balance == "none":
        weights = (hist > 0).astype(np.float64)
    log("training cell histogram: " + json.dumps({n: int(c) for n, c in zip(CLASS_NAMES, hist)}))
    log(f"class weights ({args.balance}, power {getattr(args, 'balance_power', 1.0)}, clipped to {clip}): " +
        json.dumps({n: round(float(w), 3) for n, w in zip(CLASS_NAMES, weights)}))

    seed = args.seed
    random.seed(seed)
    np.random.seed(seed)
    torch.manual_seed(seed)
    model = lowres_net.build(args.arch)
    if args.init and not state:
        model.load_state_dict(torch.load(args.init, map_location="cpu")["state_dict"])
        log(f"initialised from {args.init}")
    log(f"arch {args.arch} {lowres_net.ARCHITECTURES[args.arch]}, "
        f"{sum(p.numel() for p in model.parameters())} parameters")
    decay = [p for n, p in model.named_parameters() if p.ndim > 1]
    no_decay = [p for n, p in model.named_parameters() if p.ndim <= 1]
    opt = torch.optim.AdamW([{"params": decay, "weight_decay": args.weight_decay},
                             {"params": no_decay, "weight_decay": 0.0}], lr=args.lr)
    crop, scale = pair(args.crop, int), pair(args.scale)
    if crop[0] % 16 or crop[1] % 16 or crop[0] > dataset.WIDTH or crop[1] > dataset.HEIGHT:
        sys.exit(f"train: --crop {args.crop}: width and height must be multiples of 16 within 320x240")
    steps_per_epoch = len(train) // args.batch
    total = int(round(steps_per_epoch * args.epochs))
    warm = max(1, int(args.warmup * steps_per_epoch))
    loss_w = torch.tensor(weights, dtype=torch.float32)
    step, history, last_val = 0, [], None
    running, seen = 0.0, 0
    if state:
        model.load_state_dict(state["model"])
        opt.load_state_dict(state["optimizer"])
        step, history, last_val = state["step"], state["history"], state.get("last_val")
        running, seen = state.get("running", 0.0), state.get("seen", 0)
        torch.set_rng_state(state["torch_rng"])
        np.random.set_state(state["numpy_rng"])
        random.setstate(state["python_rng"])

    def exportable():
        return {"arch": args.arch, "state_dict": model.state_dict(), "args": vars(args),
                "epoch": step / max(1, steps_per_epoch), "step": step, "history": history,
                "class_weights": weights.tolist()}

    def checkpoint(reason):
        atomic_save({"model": model.state_dict(), "optimizer": opt.state_dict(), "step": step,
                     "epoch": step // max(1, steps_per_epoch), "args": vars(args), "history": history,
                     "last_val": last_val, "running": running, "seen": seen,
                     "torch_rng": torch.get_rng_state(), "numpy_rng": np.random.get_state(),
                     "python_rng": random.getstate(), "class_weights": weights.tolist()}, ck_path)
        atomic_save(exportable(), os.path.join(args.out, "lowres_net.pt"))
        log(f"checkpoint at step {step} ({reason}): {ck_path}")

    stop = {"signal": None}

    def on_signal(sig, _frame):
        stop["signal"] = sig
    signal.signal(signal.SIGTERM, on_signal)
    signal.signal(signal.SIGINT, on_signal)

    def run_validation(tag):
        nonlocal last_val
        if not val:
            return
        tv = time.time()
        v = validate(model, val)
        last_val = {k: {m: v[k][m] for m in ("pixel_acc", "class_acc", "miou")} for k in v}
        entry = {"step": step, "epoch": round(step / steps_per_epoch, 3), "loss": running / max(1, seen),
                 "val_pixel_acc": v["all"]["pixel_acc"], "val_class_acc": v["all"]["class_acc"],
                 "val_miou": v["all"]["miou"], "val": last_val,
                 "val_per_class": {k: {c: round(r["acc"], 4) for c, r in v[k]["per_class"].items()} for k in v}}
        history.append(entry)
        for k in sorted(v):
            log(f"validation ({tag}, step {step}) {k} ({v[k]['cells']} cells) at 40x30: pixel "
                f"{v[k]['pixel_acc']:.4f} class {v[k]['class_acc']:.4f} mIoU {v[k]['miou']:.4f}; per class " +
                " ".join(f"{c} {r['acc']:.2f}" for c, r in v[k]["per_class"].items()))
        log(f"validation took {time.time() - tv:.0f} s")

    log(f"schedule: {total} steps ({args.epochs} epochs of {steps_per_epoch} steps, batch {args.batch}, "
        f"crop {crop[0]}x{crop[1]}, scale {scale}), warm-up {warm} steps, peak lr {args.lr}")
    t_start, step_start, last_ck = time.time(), step, time.time()
    while step < total:
        epoch = step // steps_per_epoch
        b = step % steps_per_epoch
        order = np.random.default_rng([seed, epoch]).permutation(len(train))
        idx = np.sort(order[b * args.batch:(b + 1) * args.batch])
        rng = np.random.default_rng([seed, epoch, b, 1])
        x, y = make_batch(train, idx, rng, crop, scale, args.jitter)
        for g in opt.param_groups:
            g["lr"] = lr_at(step, total, warm, args.lr)
        loss = F.cross_entropy(model.logits(x), y, weight=loss_w, ignore_index=0)
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()
        step += 1
        running += loss.item() * len(idx)
        seen += len(idx)
        if step % args.log_every == 0 or step == total:
            sps = (time.time() - t_start) / max(1, step - step_start)
            eta = sps * (total - step)
            lv = last_val["all"] if last_val else None
            vtext = f"val pixel {lv['pixel_acc']:.4f} class {lv['class_acc']:.4f}" if lv else "val -"
            log(f"epoch {epoch + 1}/{math.ceil(args.epochs)} step {step}/{total} ({b + 1}/{steps_per_epoch}) "
                f"loss {running / max(1, seen):.4f} lr {lr_at(step, total, warm, args.lr):.2e} {vtext} | "
                f"{sps:.2f} s/step, ETA {eta / 60:.0f} min "
                f"({time.strftime('%H:%M', time.localtime(time.time() + eta))})")
        end_of_epoch = step % steps_per_epoch == 0
        if end_of_epoch or (args.val_every and step % args.val_every == 0) or step == total:
            run_validation("end of epoch" if end_of_epoch else "periodic")
            if end_of_epoch:
                running, seen = 0.0, 0
        if end_of_epoch or step == total:
            checkpoint("end of epoch" if end_of_epoch else "end")
            last_ck = time.time()
        elif time.time() - last_ck > 60 * args.checkpoint_minutes:
            checkpoint("periodic")
            last_ck = time.time()
        if stop["signal"] is not None or (args.stop_after and step >= args.stop_after and step < total):
            checkpoint(f"signal {stop['signal']}" if stop["signal"] is not None else "--stop-after")
            log(f"stopped at step {step}/{total}; continue with: /usr/bin/python3 tools/train/train.py "
                f"--out {args.out} --resume")
            log_file.close()
            return 1 if stop["signal"] is not None else 0
    log(f"finished {total} steps ({(time.time() - t_start) / 60:.1f} min this run)")
    log_file.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
