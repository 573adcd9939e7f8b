"""Checks an ONNX file against the engine contract (engine/cnn reads exactly this).

  /usr/bin/python3 tools/train/onnx_check.py MODEL.onnx     exit status 1 on any problem
"""
import sys

import onnx
from onnx import shape_inference

ALLOWED = {"Conv", "BatchNormalization", "Relu", "MaxPool", "Add", "ConvTranspose", "Softmax"}
INPUT = ("rgb", [1, 3, 240, 320])
OUTPUT = ("prob", [1, 14, 30, 40])


def _attrs(node):
    return {a.name: onnx.helper.get_attribute_value(a) for a in node.attribute}


def _dims(vi):
    return [d.dim_value if d.HasField("dim_value") else d.dim_param for d in vi.type.tensor_type.shape.dim]


def op_counts(path):
    counts = {}
    for n in onnx.load(path).graph.node:
        counts[n.op_type] = counts.get(n.op_type, 0) + 1
    return counts


def check(path):
    """Returns a list of problems (empty when the file meets the contract)."""
    model = onnx.load(path)
    problems = []
    try:
        onnx.checker.check_model(model)
    except onnx.checker.ValidationError as e:
        problems.append(f"onnx checker: {e}")
    opsets = {o.domain: o.version for o in model.opset_import}
    if opsets.get("", opsets.get("ai.onnx")) != 13:
        problems.append(f"opset {opsets}, expected 13")
    g = model.graph
    inits = {i.name for i in g.initializer}
    inputs = [i for i in g.input if i.name not in inits]
    if [(i.name, _dims(i)) for i in inputs] != [INPUT]:
        problems.append(f"inputs {[(i.name, _dims(i)) for i in inputs]}, expected {[INPUT]}")
    if [(o.name, _dims(o)) for o in g.output] != [OUTPUT]:
        problems.append(f"outputs {[(o.name, _dims(o)) for o in g.output]}, expected {[OUTPUT]}")
    for t in list(inputs) + list(g.output):
        if t.type.tensor_type.elem_type != onnx.TensorProto.FLOAT:
            problems.append(f"{t.name}: not float32")
    for i in g.initializer:
        if i.data_type != onnx.TensorProto.FLOAT:
            problems.append(f"initializer {i.name}: not float32")
    for n in g.node:
        where = f"node {n.name or '?'} ({n.op_type})"
        a = _attrs(n)
        if n.op_type not in ALLOWED:
            problems.append(f"{where}: op not allowed")
            continue
        if n.op_type == "Conv":
            k = list(a.get("kernel_shape", []))
            s = list(a.get("strides", [1, 1]))
            pads = list(a.get("pads", [0, 0, 0, 0]))
            if k not in ([1, 1], [3, 3], [7, 7]):
                problems.append(f"{where}: kernel {k}")
            if s not in ([1, 1], [2, 2]):
                problems.append(f"{where}: strides {s}")
            if pads[:2] != pads[2:] or pads[0] != pads[1]:
                problems.append(f"{where}: pads {pads} not symmetric")
            if a.get("group", 1) != 1 or list(a.get("dilations", [1, 1])) != [1, 1]:
                problems.append(f"{where}: group/dilation")
            if "auto_pad" in a and a["auto_pad"] not in (b"NOTSET", "NOTSET"):
                problems.append(f"{where}: auto_pad {a['auto_pad']}")
        elif n.op_type == "ConvTranspose":
            k = list(a.get("kernel_shape", []))
            s = list(a.get("strides", [1, 1]))
            pads = list(a.get("pads", [0, 0, 0, 0]))
            ok = (k == [4, 4] and s == [2, 2] and pads == [1, 1, 1, 1]) or \
                 (k == [2, 2] and s == [2, 2] and pads == [0, 0, 0, 0])
            if not ok:
                problems.append(f"{where}: kernel {k} strides {s} pads {pads}")
            if a.get("group", 1) != 1 or list(a.get("output_padding", [0, 0])) != [0, 0] \
                    or "output_shape" in a or list(a.get("dilations", [1, 1])) != [1, 1]:
                problems.append(f"{where}: group/output_padding/output_shape/dilation")
        elif n.op_type == "MaxPool":
            k = list(a.get("kernel_shape", []))
            s = list(a.get("strides", [1, 1]))
            pads = list(a.get("pads", [0, 0, 0, 0]))
            ok = (k == [3, 3] and s == [2, 2] and pads == [1, 1, 1, 1]) or \
                 (k == [2, 2] and s == [2, 2] and pads == [0, 0, 0, 0])
            if not ok or a.get("ceil_mode", 0) != 0 or len(n.output) != 1:
                problems.append(f"{where}: kernel {k} strides {s} pads {pads} ceil {a.get('ceil_mode', 0)}")
        elif n.op_type == "Softmax":
            if a.get("axis", -1) != 1:
                problems.append(f"{where}: axis {a.get('axis', -1)}, expected 1")
    try:
        inferred = shape_inference.infer_shapes(model, strict_mode=True)
        for vi in inferred.graph.value_info:
            if any(not isinstance(d, int) or d <= 0 for d in _dims(vi)):
                problems.append(f"tensor {vi.name}: shape {_dims(vi)} not fixed")
    except Exception as e:  # noqa: BLE001  (shape inference raises several types)
        problems.append(f"shape inference: {e}")
    return problems


def main():
    problems = check(sys.argv[1])
    for p in problems:
        print(p)
    print(f"{sys.argv[1]}: {'OK' if not problems else f'{len(problems)} problems'} {op_counts(sys.argv[1])}")
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
