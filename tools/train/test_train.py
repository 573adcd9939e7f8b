"""Unit tests of the training code (CPU, a few seconds).

  /usr/bin/python3 -m unittest discover -s tools/train -p 'test_*.py'
"""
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
import onnx_check  # noqa: E402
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


if __name__ == "__main__":
    unittest.main()
