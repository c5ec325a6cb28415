#!/usr/bin/env python3
"""Writes the seeds of the onnx_metadata fuzzer (fuzz/corpus/onnx_metadata/): ONNX models of a
few kB, each reaching one path of mvtrack's ONNX reading (detection/onnx_model_info.h,
detection/onnx_graph_rewrite.h), encoded here as raw protobuf (python3 standard library only;
field numbers from onnx.proto):

  metadata_static.onnx   static input [1, 3, 64, 96]; names, stride, imgsz, task metadata
  metadata_dynamic.onnx  symbolic input [batch, 3, height, width]; an initializer listed
                         among the inputs first (old exporters); mvtrack_head metadata
  head_v83.onnx          ultralytics 8.3's head: per-level Reshapes -> Concat(axis 2) ->
                         Split([64, nc]) -> box decode | Sigmoid -> Concat(axis 1)
  head_v84_e2e.onnx      8.4's: box and class logits concatenated apart, TopK after the decode
  attention.onnx         Conv(qkv) -> Reshape -> Split -> Transpose -> MatMul -> Mul(scale),
                         weights and bias that fit (the scale is folded into them)
  identity_split.onnx    Identity(initializer) and a Split with its sizes in a constant
  <model>.stripped.onnx  tests/data's ultralytics exports, the graph as exported without its
                         weights (initializers over 256 bytes cut to 16, but for the attention's
                         qkv weights; short tensor names): 0.3-0.8 MB -> under libFuzzer's 64 kB

Also the reduced reproducers of the fuzzer's findings in fuzz/regressions/onnx_metadata/.

Usage: python3 fuzz/make_onnx_seeds.py [--out fuzz/corpus/onnx_metadata]
"""
import argparse
import os
import struct

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FLOAT, INT64 = 1, 7  # TensorProto.DataType
A_FLOAT, A_INT, A_INTS = 1, 2, 7  # AttributeProto.AttributeType


def varint(v):
    v &= (1 << 64) - 1
    out = bytearray()
    while True:
        b = v & 0x7F
        v >>= 7
        out.append(b | (0x80 if v else 0))
        if not v:
            return bytes(out)


def key(field, wire):
    return varint(field << 3 | wire)


def f_int(field, v):
    return key(field, 0) + varint(v)


def f_bytes(field, b):
    if isinstance(b, str):
        b = b.encode()
    return key(field, 2) + varint(len(b)) + b


def f_float(field, v):
    return key(field, 5) + struct.pack("<f", v)


def packed_int64(field, values):
    return f_bytes(field, b"".join(varint(v) for v in values))


def tensor(name, dims, data_type, values=None, raw=None):
    t = b"".join(f_int(1, d) for d in dims) + f_int(2, data_type) + f_bytes(8, name)
    if raw is not None:
        t += f_bytes(9, raw)
    elif data_type == INT64:
        t += packed_int64(7, values)
    else:
        t += f_bytes(4, b"".join(struct.pack("<f", v) for v in values))
    return t


def attr_int(name, v):
    return f_bytes(1, name) + f_int(3, v) + f_int(20, A_INT)


def attr_ints(name, values):
    return f_bytes(1, name) + b"".join(f_int(8, v) for v in values) + f_int(20, A_INTS)


def attr_tensor(name, t):
    return f_bytes(1, name) + f_bytes(5, t) + f_int(20, 4)


def node(op, inputs, outputs, name="", attrs=()):
    n = b"".join(f_bytes(1, i) for i in inputs) + b"".join(f_bytes(2, o) for o in outputs)
    n += f_bytes(3, name or f"/{op}_{outputs[0]}") + f_bytes(4, op)
    return n + b"".join(f_bytes(5, a) for a in attrs)


def value_info(name, dims):
    shape = b"".join(f_bytes(1, f_int(1, d) if isinstance(d, int) else f_bytes(2, d)) for d in dims)
    tensor_type = f_int(1, FLOAT) + f_bytes(2, shape)
    return f_bytes(1, name) + f_bytes(2, f_bytes(1, tensor_type))


def model(nodes, inputs, outputs, initializers=(), metadata=()):
    graph = b"".join(f_bytes(1, n) for n in nodes) + f_bytes(2, "main_graph")
    graph += b"".join(f_bytes(5, t) for t in initializers)
    graph += b"".join(f_bytes(11, value_info(*i)) for i in inputs)
    graph += b"".join(f_bytes(12, value_info(*o)) for o in outputs)
    m = f_int(1, 8) + f_bytes(2, "mvtrack-seed") + f_bytes(7, graph) + f_bytes(8, f_int(2, 17))
    return m + b"".join(f_bytes(14, f_bytes(1, k) + f_bytes(2, v)) for k, v in metadata)


ULTRALYTICS_META = [("names", "{0: 'sugar', 1: 'cup-coffee'}"), ("stride", "32"), ("imgsz", "[64, 96]"),
                    ("task", "detect"), ("batch", "1")]


def level_reshapes(prefix, channels, levels=3):
    """Conv outputs of each level reshaped to [1, channels, -1], and their Concat over anchors."""
    nodes, inits, outs = [], [], []
    for i in range(levels):
        shape = f"{prefix}_shape{i}"
        inits.append(tensor(shape, [3], INT64, [1, channels, -1]))
        nodes.append(node("Reshape", [f"{prefix}_level{i}", shape], [f"{prefix}_flat{i}"]))
        outs.append(f"{prefix}_flat{i}")
    nodes.append(node("Concat", outs, [f"{prefix}_cat"], attrs=[attr_int("axis", 2)]))
    return nodes, inits


def head_v83():
    nc = 2
    nodes, inits = level_reshapes("head", 64 + nc)
    inits.append(tensor("split_sizes", [2], INT64, [64, nc]))
    nodes += [node("Split", ["head_cat", "split_sizes"], ["box", "cls"], attrs=[attr_int("axis", 1)]),
              node("Softmax", ["box"], ["dfl"], attrs=[attr_int("axis", 1)]),
              node("Sigmoid", ["cls"], ["scores"]),
              node("Concat", ["dfl", "scores"], ["output0"], attrs=[attr_int("axis", 1)])]
    return model(nodes, [("images", [1, 3, 64, 96])], [("output0", [1, 64 + nc, 126])], inits, ULTRALYTICS_META)


def head_v84_e2e():
    nc = 2
    box_nodes, box_inits = level_reshapes("box", 4)
    cls_nodes, cls_inits = level_reshapes("cls", nc)
    k = tensor("k", [1], INT64, [30])
    nodes = box_nodes + cls_nodes + [
        node("Sigmoid", ["cls_cat"], ["scores"]),
        node("Relu", ["box_cat"], ["dist"]),
        node("Concat", ["dist", "scores"], ["decoded"], attrs=[attr_int("axis", 1)]),
        node("TopK", ["decoded", "k"], ["top", "top_index"], attrs=[attr_int("axis", 2)])]
    meta = ULTRALYTICS_META + [("end2end", "True")]
    return model(nodes, [("images", [1, 3, 64, 96])], [("top", [1, 6, 30])], box_inits + cls_inits + [k], meta)


def attention(bias_length=None):
    heads, key_dim, head_dim, cin = 1, 2, 4, 4
    cout = heads * (2 * key_dim + head_dim)
    weight = tensor("qkv.weight", [cout, cin, 1, 1], FLOAT, [0.01 * i for i in range(cout * cin)])
    bias = tensor("qkv.bias", [cout], FLOAT, [0.1 * i for i in range(bias_length or cout)])
    shape = tensor("qkv_shape", [4], INT64, [1, heads, 2 * key_dim + head_dim, -1])
    scale = tensor("scale", [], FLOAT, [key_dim ** -0.5])
    nodes = [node("Conv", ["x", "qkv.weight", "qkv.bias"], ["qkv"], attrs=[attr_ints("kernel_shape", [1, 1])]),
             node("Reshape", ["qkv", "qkv_shape"], ["qkv4"]),
             node("Split", ["qkv4"], ["q", "k", "v"], attrs=[attr_int("axis", 2),
                                                               attr_ints("split", [key_dim, key_dim, head_dim])]),
             node("Transpose", ["q"], ["qt"], attrs=[attr_ints("perm", [0, 1, 3, 2])]),
             node("MatMul", ["qt", "k"], ["attn"]),
             node("Mul", ["attn", "scale"], ["attn_scaled"]),
             node("Softmax", ["attn_scaled"], ["y"], attrs=[attr_int("axis", -1)])]
    return model(nodes, [("x", [1, cin, 8, 8])], [("y", [1, heads, 64, 64])], [weight, bias, shape, scale],
                 ULTRALYTICS_META)


def identity_split():
    zeros = tensor("zeros", [4], FLOAT, [0.0] * 4)
    sizes = node("Constant", [], ["sizes"], attrs=[attr_tensor("value", tensor("", [2], INT64, [3, 1]))])
    nodes = [sizes,
             node("Identity", ["zeros"], ["bias_copy"]),
             node("Add", ["x", "bias_copy"], ["y"]),
             node("Split", ["y", "sizes"], ["a", "b"], attrs=[attr_int("axis", 1)])]
    return model(nodes, [("x", [1, 4])], [("a", [1, 3]), ("b", [1, 1])], [zeros], [("names", "{0: 'a'}")])


def split_sizes(raw):
    """A Split whose sizes constant is an INT64 tensor with `raw` as its raw_data."""
    sizes = node("Constant", [], ["sizes"], attrs=[attr_tensor("value", tensor("sizes", [2], INT64, raw=raw))])
    nodes = [sizes, node("Split", ["x", "sizes"], ["a", "b"], attrs=[attr_int("axis", 1)])]
    return model(nodes, [("x", [1, 4])], [("a", [1, 3]), ("b", [1, 1])])


def metadata_static(names=None, input_shape=(1, 3, 64, 96)):
    nodes = [node("Relu", ["images"], ["output0"])]
    meta = ULTRALYTICS_META if names is None else [("names", names)] + ULTRALYTICS_META[1:]
    return model(nodes, [("images", list(input_shape))], [("output0", list(input_shape))], [], meta)


def metadata_dynamic():
    # An initializer listed among the inputs first, as exporters before IR 4 did.
    w = tensor("w", [1], FLOAT, [1.0])
    nodes = [node("Mul", ["images", "w"], ["output0"])]
    return model(nodes, [("w", [1]), ("images", ["batch", 3, "height", "width"])],
                 [("output0", ["batch", 3, "height", "width"])], [w], [("mvtrack_head", "v8"), ("names", '{0: "person"}')])


# --- stripping the ultralytics exports: a generic protobuf walk ---

def fields(b):
    """(field, wire type, value) of one message; value is bytes for wire type 2."""
    p, out = 0, []
    while p < len(b):
        k, p = read_varint(b, p)
        f, w = k >> 3, k & 7
        if w == 0:
            v, p = read_varint(b, p)
        elif w == 1:
            v, p = b[p:p + 8], p + 8
        elif w == 2:
            n, p = read_varint(b, p)
            v, p = b[p:p + n], p + n
        elif w == 5:
            v, p = b[p:p + 4], p + 4
        else:
            raise ValueError(f"wire type {w}")
        out.append((f, w, v))
    return out


def read_varint(b, p):
    v, shift = 0, 0
    while True:
        byte = b[p]
        p += 1
        v |= (byte & 0x7F) << shift
        shift += 7
        if not byte & 0x80:
            return v, p


def encode(fs):
    out = b""
    for f, w, v in fs:
        if w == 0:
            out += f_int(f, v)
        elif w == 2:
            out += f_bytes(f, v)
        else:
            out += key(f, w) + v
    return out


def strip(model_bytes, keep=16):
    """The graph's structure alone: every initializer's data (raw_data 9, float_data 4,
    int64_data 7) over 256 bytes cut to `keep` bytes, except the attention's qkv weights (the
    rewrite reads those, the small shapes, split sizes, scales and biases); tensor names
    shortened consistently; node names and doc strings dropped."""
    names = {}

    def short(v):
        return names.setdefault(v, f"t{len(names)}".encode())

    def tensor_(t):
        whole = any(f == 8 and b"qkv" in v for f, _, v in fields(t))  # what the attention fold scales
        return encode([(f, w, short(v) if f == 8 else v[:keep] if f in (4, 7, 9) and w == 2 and len(v) > 256
                        and not whole else v) for f, w, v in fields(t) if f != 12])

    def node_(n):
        out = []
        for f, w, v in fields(n):
            if f in (3, 6):  # name, doc_string
                continue
            if f in (1, 2):  # input, output
                v = short(v)
            if f == 5:  # attribute: its tensor (Constant values)
                v = encode([(af, aw, tensor_(av) if af == 5 else av) for af, aw, av in fields(v)])
            out.append((f, w, v))
        return encode(out)

    def value_info_(vi):
        return encode([(f, w, short(v) if f == 1 else v) for f, w, v in fields(vi) if f != 3])

    def graph_(g):
        kinds = {1: node_, 5: tensor_, 11: value_info_, 12: value_info_, 13: value_info_}
        return encode([(f, w, kinds[f](v) if f in kinds else v) for f, w, v in fields(g) if f != 10])

    return encode([(f, w, graph_(v) if f == 7 else v) for f, w, v in fields(model_bytes) if f != 6])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=os.path.join(ROOT, "fuzz", "corpus", "onnx_metadata"))
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    seeds = {"metadata_static.onnx": metadata_static(), "metadata_dynamic.onnx": metadata_dynamic(),
             "head_v83.onnx": head_v83(), "head_v84_e2e.onnx": head_v84_e2e(), "attention.onnx": attention(),
             "identity_split.onnx": identity_split()}
    for name in ("ultralytics83_yolov8", "ultralytics84_yolo11", "ultralytics84_yolo26"):
        with open(os.path.join(ROOT, "tests", "data", name + ".onnx"), "rb") as f:
            seeds[name + ".stripped.onnx"] = strip(f.read())
    for name, data in sorted(seeds.items()):
        with open(os.path.join(args.out, name), "wb") as f:
            f.write(data)
        print(f"{name}: {len(data)} bytes")
    # Reduced reproducers of fuzzer findings (the findings themselves are kept beside them).
    regressions = os.path.join(ROOT, "fuzz", "regressions", "onnx_metadata")
    os.makedirs(regressions, exist_ok=True)
    found_by_review = {  # before the fuzzer ran: std::regex, std::stoi and an unchecked input size
        "names_60k_class_name.onnx": metadata_static(names="{0: '" + "a" * 60000 + "'}"),
        "names_id_out_of_range.onnx": metadata_static(names="{99999999999: 'a'}"),
        "input_size_absurd.onnx": metadata_static(input_shape=(1, 3, 1 << 40, 1 << 40)),
    }
    found_by_fuzzer = {  # CI's 10 s run (UBSan: memcpy to the null data of an empty vector) and its kin
        "split_sizes_without_data.onnx": split_sizes(b""),
        "split_sizes_cut_mid_value.onnx": split_sizes(b"\x03" + b"\x00" * 6),
    }
    for name, data in {"attention_bias_shorter_than_conv.onnx": attention(bias_length=3), **found_by_review,
                       **found_by_fuzzer}.items():
        with open(os.path.join(regressions, name), "wb") as f:
            f.write(data)
        print(f"regressions/{name}: {len(data)} bytes")


if __name__ == "__main__":
    main()
