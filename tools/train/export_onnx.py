"""Exports a trained Low-Res Net to ONNX in the form the engine (engine/cnn) reads.

  /usr/bin/python3 tools/train/export_onnx.py --checkpoint RUN/lowres_net.pt --out MODEL.onnx

The contract: opset 13, float32, fixed shapes, input "rgb" [1,3,240,320] holding
(RGB/255 - mean)/std, output "prob" [1,14,30,40] softmax probabilities; ops only
Conv, BatchNormalization, Relu, MaxPool, Add, ConvTranspose, Softmax(axis=1).
Batch norms are folded into the preceding convolution (the exporter does it for
Conv, this script for the ConvTranspose). The exported file is checked (op list,
attributes, shapes) and its output compared with torch's and with OpenCV dnn's.
"""
import argparse
import copy
import os
import sys

import numpy as np
import onnx
import torch
import torch.nn as nn

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lowres_net  # noqa: E402
import onnx_check  # noqa: E402


def fold_transposed_bn(model):
    """Returns a copy whose up_features ConvTranspose absorbs up_bn (eval statistics)."""
    m = copy.deepcopy(model).eval()
    ct, bn = m.up_features, m.up_bn
    scale = bn.weight / torch.sqrt(bn.running_var + bn.eps)          # per output channel
    folded = nn.ConvTranspose2d(ct.in_channels, ct.out_channels, ct.kernel_size,
                                stride=ct.stride, padding=ct.padding, bias=True)
    with torch.no_grad():
        folded.weight.copy_(ct.weight * scale.view(1, -1, 1, 1))     # weight is [Cin, Cout, k, k]
        b = ct.bias if ct.bias is not None else torch.zeros_like(bn.running_mean)
        folded.bias.copy_((b - bn.running_mean) * scale + bn.bias)
    m.up_features = folded
    m.up_bn = nn.Identity()
    return m


def export(model, path):
    model = fold_transposed_bn(model).eval()
    dummy = torch.zeros(1, 3, lowres_net_input_h(), lowres_net_input_w())
    torch.onnx.export(model, dummy, path, opset_version=13, input_names=["rgb"],
                      output_names=["prob"], do_constant_folding=True,
                      training=torch.onnx.TrainingMode.EVAL)
    onnx.save(remove_identities(onnx.load(path)), path)
    return model


def remove_identities(m):
    """Drops the Identity nodes torch's exporter emits when it shares equal initializers
    (e.g. the zero biases of several folded convolutions): each consumer gets its own
    copy of the initializer, or the Identity's input for a graph tensor."""
    g = m.graph
    inits = {i.name: i for i in g.initializer}
    graph_outputs = {o.name for o in g.output}
    for node in [n for n in g.node if n.op_type == "Identity"]:
        src, dst = node.input[0], node.output[0]
        if src in inits:
            copy_ = onnx.TensorProto()
            copy_.CopyFrom(inits[src])
            copy_.name = dst
            g.initializer.append(copy_)
        elif dst not in graph_outputs:
            for other in g.node:
                for k, name in enumerate(other.input):
                    if name == dst:
                        other.input[k] = src
        else:
            continue
        g.node.remove(node)
    used = {name for n in g.node for name in n.input}
    for i in [i for i in g.initializer if i.name not in used]:
        g.initializer.remove(i)
    return m


def lowres_net_input_h():
    return 240


def lowres_net_input_w():
    return 320


def load_checkpoint(path):
    ck = torch.load(path, map_location="cpu")
    model = lowres_net.build(ck["arch"])
    model.load_state_dict(ck["state_dict"])
    return model.eval(), ck


def compare(model, path, inputs):
    """Max relative error of the ONNX file under OpenCV dnn vs torch, and argmax agreement."""
    import cv2
    net = cv2.dnn.readNetFromONNX(path)
    worst, agree, cells = 0.0, 0, 0
    for x in inputs:
        with torch.no_grad():
            ref = model(x).numpy()
        net.setInput(x.numpy())
        got = net.forward()
        worst = max(worst, float(np.abs(got - ref).max() / max(1e-12, np.abs(ref).max())))
        agree += int((got.argmax(1) == ref.argmax(1)).sum())
        cells += ref.shape[2] * ref.shape[3]
    return worst, agree / cells


def main(argv=None):
    p = argparse.ArgumentParser(description="Export the Low-Res Net to ONNX.")
    p.add_argument("--checkpoint", required=True)
    p.add_argument("--out", required=True)
    args = p.parse_args(argv)
    model, _ = load_checkpoint(args.checkpoint)
    folded = export(model, args.out)
    problems = onnx_check.check(args.out)
    if problems:
        print("ONNX check FAILED:\n  " + "\n  ".join(problems))
        sys.exit(1)
    g = torch.Generator().manual_seed(0)
    inputs = [torch.randn(1, 3, 240, 320, generator=g) for _ in range(3)]
    with torch.no_grad():
        fold_err = max(float((folded(x) - model(x)).abs().max()) for x in inputs)
    worst, agree = compare(model, args.out, inputs)
    print(f"{args.out}: {os.path.getsize(args.out)} bytes, ops {onnx_check.op_counts(args.out)}")
    print(f"BN folding vs torch: max abs error {fold_err:.2e}")
    print(f"OpenCV dnn vs torch: max relative error {worst:.2e}, argmax agreement {agree:.5f}")
    if worst > 1e-4 or agree < 0.999:
        sys.exit(1)


if __name__ == "__main__":
    main()
