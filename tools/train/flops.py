"""FLOPs per frame of an ONNX model, read from the graph itself.

A multiply-add counts as 2 FLOPs. Conv and ConvTranspose are counted exactly
(2 * Cin/group * k_h * k_w per output element, and per input element for the
transposed convolution); element-wise ops (Add, Relu, MaxPool window compares,
BatchNormalization, Softmax) are counted separately as "elementwise" so the
convolution figure stays comparable with GFLOP/s of the engine's kernels.

Usage: /usr/bin/python3 tools/train/flops.py MODEL.onnx
"""
import argparse
import json
import sys

import numpy as np
import onnx
from onnx import numpy_helper, shape_inference


def _shapes(model):
    inferred = shape_inference.infer_shapes(model)
    shapes = {}
    for vi in list(inferred.graph.value_info) + list(inferred.graph.input) + list(inferred.graph.output):
        dims = [d.dim_value for d in vi.type.tensor_type.shape.dim]
        shapes[vi.name] = dims
    for init in model.graph.initializer:
        shapes[init.name] = list(init.dims)
    return shapes


def _attr(node, name, default=None):
    for a in node.attribute:
        if a.name == name:
            return onnx.helper.get_attribute_value(a)
    return default


def count(model):
    """Returns {"conv": FLOPs of Conv/ConvTranspose, "elementwise": the rest, "per_op": {...}}."""
    shapes = _shapes(model)
    conv = 0
    elementwise = 0
    per_op = {}
    for node in model.graph.node:
        out = shapes[node.output[0]]
        n_out = int(np.prod(out))
        if node.op_type == "Conv":
            w = shapes[node.input[1]]                  # [Cout, Cin/g, kh, kw]
            f = 2 * n_out * w[1] * w[2] * w[3]
            if len(node.input) > 2:
                f += n_out                             # bias
            conv += f
        elif node.op_type == "ConvTranspose":
            x = shapes[node.input[0]]                  # [N, Cin, H, W]
            w = shapes[node.input[1]]                  # [Cin, Cout/g, kh, kw]
            f = 2 * int(np.prod(x)) * w[1] * w[2] * w[3]
            if len(node.input) > 2:
                f += n_out
            conv += f
        elif node.op_type == "MaxPool":
            k = _attr(node, "kernel_shape")
            f = n_out * (int(np.prod(k)) - 1)
            elementwise += f
        elif node.op_type == "Softmax":
            f = 4 * n_out                              # exp, sum, max, divide
            elementwise += f
        elif node.op_type == "BatchNormalization":
            f = 2 * n_out
            elementwise += f
        else:
            f = n_out
            elementwise += f
        per_op[node.op_type] = per_op.get(node.op_type, 0) + f
    return {"conv": conv, "elementwise": elementwise, "total": conv + elementwise,
            "per_op": per_op}


def parameters(model):
    return int(sum(numpy_helper.to_array(i).size for i in model.graph.initializer))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("model")
    args = p.parse_args(argv)
    m = onnx.load(args.model)
    c = count(m)
    c["parameters"] = parameters(m)
    json.dump(c, sys.stdout, indent=2)
    print()


if __name__ == "__main__":
    main()
