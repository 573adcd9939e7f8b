"""Unit tests of the training code (CPU, a few seconds).

  /usr/bin/python3 -m unittest discover -s tools/train -p 'test_*.py'
"""
import contextlib
import io
import os
import sys
import tempfile
import unittest

import cv2
import numpy as np
import onnx
import torch
from onnx import helper, TensorProto

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dataset  # noqa: E402
import export_onnx  # noqa: E402
import flops  # noqa: E402
import lowres_net  # noqa: E402
import make_data  # noqa: E402
import onnx_check  # noqa: E402
import seeds  # noqa: E402
import train  # noqa: E402
from metrics import Confusion, upsample_nearest  # noqa: E402


def brute_block_labels(labels, block):
    """Independent reference: a plain loop with a dictionary per block."""
    h, w = labels.shape
    out = np.zeros((h // block, w // block), np.uint8)
    for by in range(h // block):
        for bx in range(w // block):
            counts = {}
            for v in labels[by * block:(by + 1) * block, bx * block:(bx + 1) * block].ravel():
                if v != 0:
                    counts[int(v)] = counts.get(int(v), 0) + 1
            if counts:
                best = max(counts.values())
                out[by, bx] = min(c for c, n in counts.items() if n == best)
    return out


class BlockLabels(unittest.TestCase):
    def test_matches_brute_force_on_random_labels(self):
        rng = np.random.default_rng(7)
        for classes in (3, 14):
            labels = rng.integers(0, classes, (120, 72)).astype(np.uint8)
            np.testing.assert_array_equal(dataset.block_labels(labels),
                                          brute_block_labels(labels, 8))

    def test_rules(self):
        lab = np.zeros((8, 32), np.uint8)
        lab[:, 0:8] = 0                        # all unknown -> 0
        lab[:, 8:16] = 0
        lab[0, 8] = 5                          # one known pixel among unknown -> that class
        lab[:, 16:24] = 4
        lab[:4, 16:24] = 9                     # 32 vs 32: tie -> lowest id (4)
        lab[:, 24:32] = 12
        lab[:5, 24:32] = 3                     # 40 vs 24 -> 3
        np.testing.assert_array_equal(dataset.block_labels(lab), [[0, 5, 4, 3]])


class Metrics(unittest.TestCase):
    def test_hand_computed(self):
        c = Confusion(4)
        truth = np.array([1, 1, 1, 2, 2, 3, 0, 0])
        pred = np.array([1, 1, 2, 2, 0, 3, 3, 1])   # last two ignored (truth unknown)
        c.add(truth, pred)
        s = c.summary()
        self.assertAlmostEqual(s["pixel_acc"], 4 / 6)
        self.assertAlmostEqual(s["class_acc"], (2 / 3 + 1 / 2 + 1) / 3)
        # IoU: class 1: 2/(3+2-2)=2/3; class 2: 1/(2+2-1)=1/3; class 3: 1/1
        self.assertAlmostEqual(s["miou"], (2 / 3 + 1 / 3 + 1) / 3)
        self.assertEqual(s["cells"], 6)

    def test_upsample(self):
        up = upsample_nearest(np.array([[1, 2], [3, 4]]), 8)
        self.assertEqual(up.shape, (16, 16))
        self.assertEqual(up[7, 7], 1)
        self.assertEqual(up[7, 8], 2)
        self.assertEqual(up[8, 0], 3)


class Network(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        torch.manual_seed(3)
        cls.model = lowres_net.build("tiny").eval()
        # Non-trivial batch-norm statistics so that folding is actually exercised.
        with torch.no_grad():
            for m in cls.model.modules():
                if isinstance(m, torch.nn.BatchNorm2d):
                    m.running_mean.uniform_(-0.5, 0.5)
                    m.running_var.uniform_(0.5, 2.0)
                    m.weight.uniform_(0.5, 1.5)
                    m.bias.uniform_(-0.2, 0.2)
        cls.tmp = tempfile.TemporaryDirectory()
        cls.path = os.path.join(cls.tmp.name, "tiny.onnx")
        export_onnx.export(cls.model, cls.path)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_output_is_40x30_probabilities(self):
        with torch.no_grad():
            p = self.model(torch.randn(2, 3, 240, 320))
        self.assertEqual(tuple(p.shape), (2, 14, 30, 40))
        torch.testing.assert_close(p.sum(1), torch.ones(2, 30, 40))

    def test_export_meets_contract(self):
        self.assertEqual(onnx_check.check(self.path), [])
        ops = onnx_check.op_counts(self.path)
        self.assertEqual(ops["ConvTranspose"], 2)
        self.assertEqual(ops["Softmax"], 1)

    def test_opencv_dnn_matches_torch(self):
        g = torch.Generator().manual_seed(1)
        worst, agree = export_onnx.compare(self.model, self.path,
                                           [torch.randn(1, 3, 240, 320, generator=g)])
        self.assertLess(worst, 1e-4)
        self.assertGreaterEqual(agree, 0.999)

    def test_check_rejects_foreign_ops(self):
        m = onnx.load(self.path)
        out = m.graph.output[0].name
        m.graph.node[-1].output[0] = "pre"
        shape = helper.make_tensor("shape", TensorProto.INT64, [4], [1, 14, 30, 40])
        m.graph.initializer.append(shape)
        m.graph.node.append(helper.make_node("Reshape", ["pre", "shape"], [out], name="bad"))
        bad = os.path.join(self.tmp.name, "bad.onnx")
        onnx.save(m, bad)
        problems = onnx_check.check(bad)
        self.assertTrue(any("bad (Reshape)" in p for p in problems), problems)

    def test_flops_match_module_count(self):
        """The ONNX graph count against multiply-adds counted from torch modules by hooks."""
        flops_seen = []

        def hook(mod, inp, out):
            k = mod.kernel_size[0] * mod.kernel_size[1]
            if isinstance(mod, torch.nn.ConvTranspose2d):
                n = 2 * inp[0].numel() * mod.out_channels * k
                n += out.numel() if mod.bias is not None else 0
            else:
                # Every Conv2d has a bias after export: its own or its folded batch norm's.
                n = 2 * out.numel() * mod.in_channels * k + out.numel()
            flops_seen.append(n)

        folded = export_onnx.fold_transposed_bn(self.model)
        for mod in folded.modules():
            if isinstance(mod, (torch.nn.Conv2d, torch.nn.ConvTranspose2d)):
                mod.register_forward_hook(hook)
        with torch.no_grad():
            folded(torch.zeros(1, 3, 240, 320))
        self.assertEqual(flops.count(onnx.load(self.path))["conv"], sum(flops_seen))


class Folders(unittest.TestCase):
    def test_reads_rooms_and_resizes(self):
        with tempfile.TemporaryDirectory() as d:
            room = os.path.join(d, "val", "room_0000")
            os.makedirs(os.path.join(room, "rgb"))
            os.makedirs(os.path.join(room, "labels"))
            lab = np.full((480, 640), 12, np.uint8)
            lab[:160] = 3
            rgb = np.zeros((480, 640, 3), np.uint8)
            rgb[..., 2] = 200                  # red in RGB order: BGR channel 2
            for stem in ("000001", "000000"):
                cv2.imwrite(os.path.join(room, "rgb", stem + ".png"), rgb)
                cv2.imwrite(os.path.join(room, "labels", stem + ".png"), lab)
            cv2.imwrite(os.path.join(room, "rgb", "000002.png"), rgb)   # no labels: skipped
            split = dataset.Split(os.path.join(d, "val"), os.path.join(d, "cache"))
            self.assertEqual(len(split), 2)
            self.assertEqual(split.rgb.shape, (2, 240, 320, 3))
            self.assertEqual(int(split.rgb[0, 0, 0, 0]), 200)
            self.assertEqual(split.blocks.shape, (2, 30, 40))
            self.assertTrue((split.blocks[:, :10] == 3).all() and (split.blocks[:, 10:] == 12).all())
            again = dataset.Split(os.path.join(d, "val"), os.path.join(d, "cache"))
            np.testing.assert_array_equal(again.blocks, split.blocks)


def write_room(root, name, frames, size=(320, 240), header=None, depth=False, seed=0):
    """A room folder of `frames` frames: striped labels (ceiling / wall / floor / a chair block)
    and an RGB that encodes them, so a network can learn something in a few steps."""
    w, h = size
    room = os.path.join(root, name)
    for sub in ("rgb", "labels") + (("depth",) if depth else ()):
        os.makedirs(os.path.join(room, sub))
    rng = np.random.default_rng(seed)
    colours = {3: (200, 200, 255), 12: (150, 150, 150), 5: (90, 60, 30), 4: (20, 40, 220)}
    for i in range(frames):
        lab = np.full((h, w), 12, np.uint8)
        lab[:h // 4] = 3
        lab[3 * h // 4:] = 5
        x0 = int(rng.integers(0, w // 2))
        lab[h // 2:3 * h // 4, x0:x0 + w // 4] = 4
        rgb = np.zeros((h, w, 3), np.uint8)
        for c, col in colours.items():
            rgb[lab == c] = col
        stem = f"{i:06d}"
        cv2.imwrite(os.path.join(room, "rgb", stem + ".png"), rgb[:, :, ::-1].copy())
        cv2.imwrite(os.path.join(room, "labels", stem + ".png"), lab)
        if depth:
            cv2.imwrite(os.path.join(room, "depth", stem + ".png"), np.full((h, w), 5000, np.uint16))
    if header:
        with open(os.path.join(room, "rgb.txt"), "w") as fh:
            fh.write(f"# {header}\n# timestamp filename\n")
    return room


class RealDataLayout(unittest.TestCase):
    def test_640x480_rooms_with_depth_pool_with_synthetic_ones(self):
        with tempfile.TemporaryDirectory() as d:
            real = os.path.join(d, "real")
            write_room(os.path.join(real, "train"), "scene_a", 3, size=(640, 480), depth=True)
            write_room(os.path.join(real, "train"), "scene_b", 2, size=(640, 480))
            synth = os.path.join(d, "synth")
            write_room(os.path.join(synth, "train"), "seq_20000", 2, header="semap synth seed 20000: colour images")
            a = dataset.Split(os.path.join(real, "train"), os.path.join(d, "cache"))
            b = dataset.Split(os.path.join(synth, "train"), os.path.join(d, "cache"))
            self.assertEqual(a.rgb.shape, (5, 240, 320, 3))
            self.assertEqual(a.labels.shape, (5, 240, 320))
            self.assertEqual(list(a.room), [0, 0, 0, 1, 1])
            self.assertEqual(a.seeds, [("real", None), ("real", None)])
            np.testing.assert_array_equal(a.blocks[0, :7], 3)          # 60 of 240 rows: cells 0..6 ceiling
            np.testing.assert_array_equal(a.blocks[0, 23:], 5)        # rows 180.. floor
            self.assertEqual(tuple(int(v) for v in a.rgb[0, 0, 0]), (200, 200, 255))   # RGB order
            frames = dataset.Frames([a, b])
            self.assertEqual(len(frames), 7)
            self.assertEqual(list(frames.source), ["real"] * 5 + ["handheld"] * 2)
            rgb, lab = frames.frame(6)
            np.testing.assert_array_equal(rgb, b.rgb[1])
            np.testing.assert_array_equal(lab, b.labels[1])

    def test_rejects_bad_label_images(self):
        with tempfile.TemporaryDirectory() as d:
            room = write_room(os.path.join(d, "train"), "r", 1)
            cv2.imwrite(os.path.join(room, "labels", "000000.png"), np.full((240, 320), 14, np.uint8))
            with self.assertRaisesRegex(ValueError, "class id 14"):
                dataset.Split(os.path.join(d, "train"))
            cv2.imwrite(os.path.join(room, "labels", "000000.png"), np.zeros((240, 320, 3), np.uint8))
            with self.assertRaisesRegex(ValueError, "single-channel"):
                dataset.Split(os.path.join(d, "train"))


class ReservedSeeds(unittest.TestCase):
    def test_hash_matches_the_engine(self):
        # Values printed by engine/io/synth_random.hpp's synth::hash(seed, 0x200f, room).
        self.assertEqual(seeds.training_room_seed(2026, 0), 3916029785117239082)
        self.assertEqual(seeds.training_room_seed(2027, 439), 13828491409414311128)

    def test_reserved_sequence_seed_is_refused(self):
        with tempfile.TemporaryDirectory() as d:
            write_room(os.path.join(d, "train"), "seq_20000", 1, header="semap synth seed 20000: colour images")
            dataset.Split(os.path.join(d, "train"))                    # allowed
            write_room(os.path.join(d, "train"), "seq_7005", 1, header="semap synth seed 7005: colour images")
            with self.assertRaisesRegex(seeds.SeedError, "seed 7005"):
                dataset.Split(os.path.join(d, "train"))

    def test_training_set_rooms_and_unknown_synthetic_folders(self):
        with tempfile.TemporaryDirectory() as d:
            room = write_room(os.path.join(d, "train"), "room_0003", 1,
                              header="semap synth training room room_0003: colour images")
            with self.assertRaises(seeds.SeedError):                  # no dataset.json: seed unknown
                seeds.room_seed(room)
            with open(os.path.join(d, "dataset.json"), "w") as fh:
                fh.write('{"generator": "semap synth --training-set", "seed": 2026}')
            self.assertEqual(seeds.room_seed(room), ("training-set", seeds.training_room_seed(2026, 3)))
            self.assertIn(101, seeds.RESERVED_SEEDS)
            self.assertIn(7020, seeds.RESERVED_SEEDS)
            self.assertNotIn(7021, seeds.RESERVED_SEEDS)

    def test_make_data_refuses_reserved_ranges(self):
        with tempfile.TemporaryDirectory() as d:
            with self.assertRaises(SystemExit):
                make_data.main(["--semap", "/nonexistent", "--out", d, "--handheld-val", "100:104"])


class SheetDecoding(unittest.TestCase):
    def test_labels_by_palette_and_text_box_unknown(self):
        rng = np.random.default_rng(2)
        rows = 2
        sheet = np.full((make_data.SHEET_TOP + rows * 244, 3 * 324 - 4, 3), 255, np.uint8)
        truth = []
        for i in range(rows):
            lab = rng.integers(0, 14, (240, 320)).astype(np.uint8)
            y = make_data.SHEET_TOP + i * 244
            sheet[y:y + 240, 0:320] = 77
            sheet[y:y + 240, 648:968] = np.array(make_data.PALETTE, np.uint8)[lab]
            truth.append(lab)
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "s.png")
            cv2.imwrite(path, sheet[:, :, ::-1].copy())
            out = make_data.decode_sheet(path, rows)
        for (rgb, lab), t in zip(out, truth):
            self.assertEqual(rgb.shape, (240, 320, 3))
            outside = np.ones((240, 320), bool)
            outside[3:20, 3:146] = False
            self.assertTrue((rgb[outside] == 77).all())
            self.assertLessEqual(int(np.abs(rgb[~outside].astype(int) - 77).max()), 5)   # inpainted text box
            t = t.copy()
            t[:24, :152] = 0
            np.testing.assert_array_equal(lab, t)


class Balancing(unittest.TestCase):
    def test_median_frequency_known_answer(self):
        blocks = np.array([0] * 100 + [1] * 10 + [2] * 20 + [3] * 40, np.uint8).reshape(10, 17)
        w, hist = train.class_weights(blocks, clip=(0.1, 10), num_classes=5)
        # f = 1/7, 2/7, 4/7 (class 0 ignored, class 4 absent); median 2/7.
        np.testing.assert_allclose(w, [0, 2.0, 1.0, 0.5, 0])
        self.assertEqual(list(hist), [0, 10, 20, 40, 0])
        w, _ = train.class_weights(blocks, clip=(0.6, 1.5), num_classes=5)
        np.testing.assert_allclose(w, [0, 1.5, 1.0, 0.6, 0])
        w, _ = train.class_weights(blocks, clip=(0.1, 10), num_classes=5, power=0.5)
        np.testing.assert_allclose(w, [0, 2 ** 0.5, 1.0, 0.5 ** 0.5, 0])


class Augmentation(unittest.TestCase):
    def test_crop_scale_flip_keep_cells_right(self):
        lab = np.full((240, 320), 12, np.uint8)
        lab[:, 160:] = 5                         # right half floor
        lab[:8] = 3                              # top cell row ceiling
        rgb = np.zeros((240, 320, 3), np.uint8)
        rgb[lab == 5] = (255, 0, 0)
        rgb[lab == 3] = (0, 255, 0)
        blocks = dataset.block_labels(lab)
        for k in range(20):
            rng = np.random.default_rng(k)
            x, y = train.augment_one(rgb, lab, blocks, rng, (240, 176), (0.75, 1.5), jitter=0.0)
            self.assertEqual(x.shape, (176, 240, 3))
            self.assertEqual(y.shape, (22, 30))
            # Every cell's label agrees with the colour of its pixels.
            cx = x.reshape(22, 8, 30, 8, 3).mean(axis=(1, 3))
            red = cx[..., 0] >= 0.45          # a tie (half the cell) goes to the lower id
            green = cx[..., 1] >= 0.45
            self.assertTrue(((y == 5) <= red).all() and ((y == 3) <= green).all(), k)
            self.assertTrue((red & (cx[..., 0] > 0.99) <= (y == 5)).all(), k)
            x2, _ = train.augment_one(rgb, lab, blocks, np.random.default_rng(k), (240, 176), (0.75, 1.5), 1.0)
            self.assertEqual(x2.shape, x.shape)
            self.assertTrue((x2 >= 0).all() and (x2 <= 1).all())


class Resume(unittest.TestCase):
    def test_interrupted_run_ends_with_the_same_weights(self):
        with tempfile.TemporaryDirectory() as d:
            data = os.path.join(d, "data")
            write_room(os.path.join(data, "train"), "a", 3, seed=1)
            write_room(os.path.join(data, "train"), "b", 3, seed=2)
            write_room(os.path.join(data, "val"), "c", 2, seed=3)
            common = ["--data", data, "--arch", "tiny", "--epochs", "2", "--batch", "2", "--crop", "160,112",
                      "--scale", "0.8,1.2", "--lr", "0.01", "--threads", "1", "--cache", os.path.join(d, "cache"),
                      "--log-every", "1"]
            with contextlib.redirect_stdout(io.StringIO()):
                self.assertEqual(train.main(common + ["--out", os.path.join(d, "whole")]), 0)
                self.assertEqual(train.main(common + ["--out", os.path.join(d, "cut"), "--stop-after", "4"]), 0)
                cut = torch.load(os.path.join(d, "cut", "checkpoint.pt"))
                self.assertEqual(cut["step"], 4)
                self.assertEqual(train.main(["--out", os.path.join(d, "cut"), "--resume", "--threads", "1"]), 0)
            a = torch.load(os.path.join(d, "whole", "lowres_net.pt"))
            b = torch.load(os.path.join(d, "cut", "lowres_net.pt"))
            self.assertEqual(a["step"], 6)
            self.assertEqual(b["step"], 6)
            for k in a["state_dict"]:
                self.assertTrue(torch.equal(a["state_dict"][k], b["state_dict"][k]), k)
            self.assertEqual([h["loss"] for h in a["history"]], [h["loss"] for h in b["history"]])
            with open(os.path.join(d, "cut", "training_log.txt")) as fh:
                log = fh.read()
            self.assertIn("resuming", log)
            self.assertIn("ETA", log)
            self.assertFalse(os.path.exists(os.path.join(d, "cut", "checkpoint.pt.tmp")))
            # --epochs with --resume extends the schedule of a run.
            with contextlib.redirect_stdout(io.StringIO()):
                self.assertEqual(train.main(["--out", os.path.join(d, "cut"), "--resume", "--epochs", "3",
                                             "--threads", "1"]), 0)
            c = torch.load(os.path.join(d, "cut", "lowres_net.pt"))
            self.assertEqual(c["step"], 9)
            self.assertEqual(c["args"]["epochs"], 3)
            self.assertEqual(c["args"]["epochs_before_resume"], [[6, 2.0]])


if __name__ == "__main__":
    unittest.main()
