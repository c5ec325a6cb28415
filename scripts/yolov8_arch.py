#!/usr/bin/python3
"""YOLOv8 detection architecture (n/s/m/l/x) in plain torch, as ultralytics builds it.

Conv-BN-SiLU, C2f, SPPF, PAN-FPN neck and the decoupled anchor-free Detect head with DFL.
The exported output is [1, 4 + nc, N]: cx, cy, w, h in input pixels, then the sigmoid
class scores; no objectness, no NMS (ultralytics' ONNX export layout). Weights are random:
this module exists to prove which runtime loads and runs the real graph, and how fast.

Usage: yolov8_arch.py --scale n --imgsz 640 --out DIR  (writes yolov8n.onnx / .torchscript)
"""
import argparse
import math
import os

import torch
import torch.nn as nn

# depth, width, max_channels multipliers of ultralytics' yolov8.yaml.
SCALES = {"n": (0.33, 0.25, 1024), "s": (0.33, 0.50, 1024), "m": (0.67, 0.75, 768),
          "l": (1.00, 1.00, 512), "x": (1.00, 1.25, 512)}


class Conv(nn.Module):
    def __init__(self, c1, c2, k=1, s=1, p=None, g=1):
        super().__init__()
        self.conv = nn.Conv2d(c1, c2, k, s, k // 2 if p is None else p, groups=g, bias=False)
        self.bn = nn.BatchNorm2d(c2, eps=1e-3, momentum=0.03)
        self.act = nn.SiLU()

    def forward(self, x):
        return self.act(self.bn(self.conv(x)))


class Bottleneck(nn.Module):
    def __init__(self, c1, c2, shortcut=True, e=1.0):
        super().__init__()
        c_ = int(c2 * e)
        self.cv1 = Conv(c1, c_, 3)
        self.cv2 = Conv(c_, c2, 3)
        self.add = shortcut and c1 == c2

    def forward(self, x):
        y = self.cv2(self.cv1(x))
        return x + y if self.add else y


class C2f(nn.Module):
    def __init__(self, c1, c2, n=1, shortcut=False, e=0.5):
        super().__init__()
        self.c = int(c2 * e)
        self.cv1 = Conv(c1, 2 * self.c, 1)
        self.cv2 = Conv((2 + n) * self.c, c2, 1)
        self.m = nn.ModuleList(Bottleneck(self.c, self.c, shortcut) for _ in range(n))

    def forward(self, x):
        # ultralytics' export uses split(); chunk gives the same graph (one Split node).
        y = list(self.cv1(x).split((self.c, self.c), 1))
        y.extend(m(y[-1]) for m in self.m)
        return self.cv2(torch.cat(y, 1))


class SPPF(nn.Module):
    def __init__(self, c1, c2, k=5):
        super().__init__()
        c_ = c1 // 2
        self.cv1 = Conv(c1, c_, 1)
        self.cv2 = Conv(c_ * 4, c2, 1)
        self.m = nn.MaxPool2d(k, 1, k // 2)

    def forward(self, x):
        x = self.cv1(x)
        y1 = self.m(x)
        y2 = self.m(y1)
        return self.cv2(torch.cat((x, y1, y2, self.m(y2)), 1))


class DFL(nn.Module):
    def __init__(self, c1=16):
        super().__init__()
        self.conv = nn.Conv2d(c1, 1, 1, bias=False).requires_grad_(False)
        self.conv.weight.data[:] = torch.arange(c1, dtype=torch.float).view(1, c1, 1, 1)
        self.c1 = c1

    def forward(self, x):
        b, _, a = x.shape
        return self.conv(x.view(b, 4, self.c1, a).transpose(2, 1).softmax(1)).view(b, 4, a)


class Detect(nn.Module):
    def __init__(self, nc, ch, strides=(8, 16, 32)):
        super().__init__()
        self.nc, self.nl, self.reg_max = nc, len(ch), 16
        self.no = nc + self.reg_max * 4
        self.stride = strides
        c2 = max(16, ch[0] // 4, self.reg_max * 4)
        c3 = max(ch[0], min(self.nc, 100))
        self.cv2 = nn.ModuleList(nn.Sequential(Conv(x, c2, 3), Conv(c2, c2, 3),
                                               nn.Conv2d(c2, 4 * self.reg_max, 1)) for x in ch)
        self.cv3 = nn.ModuleList(nn.Sequential(Conv(x, c3, 3), Conv(c3, c3, 3),
                                               nn.Conv2d(c3, self.nc, 1)) for x in ch)
        self.dfl = DFL(self.reg_max)
        self.raw_head = False
        self.register_buffer("anchors", torch.zeros(1, 2, 0), persistent=False)
        self.register_buffer("strides", torch.zeros(1, 0), persistent=False)

    def set_input_size(self, height, width):
        anchors, strides = [], []
        for s in self.stride:
            h, w = height // s, width // s
            sy, sx = torch.meshgrid(torch.arange(h, dtype=torch.float) + 0.5,
                                    torch.arange(w, dtype=torch.float) + 0.5, indexing="ij")
            anchors.append(torch.stack((sx, sy), -1).view(-1, 2))
            strides.append(torch.full((h * w, 1), float(s)))
        self.anchors = torch.cat(anchors).transpose(0, 1).unsqueeze(0).contiguous()
        self.strides = torch.cat(strides).transpose(0, 1).contiguous()

    def forward(self, x):
        shape = x[0].shape
        for i in range(self.nl):
            x[i] = torch.cat((self.cv2[i](x[i]), self.cv3[i](x[i])), 1)
        # Anchors are constants of the static input size (set_input_size), as in ultralytics'
        # export: the graph then holds them as initializers, not as a meshgrid subgraph.
        anchors, strides = self.anchors, self.strides
        xcat = torch.cat([xi.view(shape[0], self.no, -1) for xi in x], 2)
        if self.raw_head:
            # [1, 4*16 + nc, N]: DFL logits and class logits; mvtrack decodes the rest.
            return xcat
        box, cls = xcat.split((self.reg_max * 4, self.nc), 1)
        lt, rb = self.dfl(box).chunk(2, 1)
        x1y1, x2y2 = anchors - lt, anchors + rb
        dbox = torch.cat(((x1y1 + x2y2) / 2, x2y2 - x1y1), 1) * strides
        return torch.cat((dbox, cls.sigmoid()), 1)


class YOLOv8(nn.Module):
    def __init__(self, scale="n", nc=80):
        super().__init__()
        d, w, mc = SCALES[scale]

        def ch(c):
            return int(math.ceil(min(c, mc) * w / 8) * 8)

        def n(r):
            return max(round(r * d), 1)

        self.b0 = Conv(3, ch(64), 3, 2)
        self.b1 = Conv(ch(64), ch(128), 3, 2)
        self.b2 = C2f(ch(128), ch(128), n(3), True)
        self.b3 = Conv(ch(128), ch(256), 3, 2)
        self.b4 = C2f(ch(256), ch(256), n(6), True)
        self.b5 = Conv(ch(256), ch(512), 3, 2)
        self.b6 = C2f(ch(512), ch(512), n(6), True)
        self.b7 = Conv(ch(512), ch(1024), 3, 2)
        self.b8 = C2f(ch(1024), ch(1024), n(3), True)
        self.b9 = SPPF(ch(1024), ch(1024), 5)
        self.up = nn.Upsample(None, 2, "nearest")
        self.h12 = C2f(ch(1024) + ch(512), ch(512), n(3))
        self.h15 = C2f(ch(512) + ch(256), ch(256), n(3))
        self.h16 = Conv(ch(256), ch(256), 3, 2)
        self.h18 = C2f(ch(256) + ch(512), ch(512), n(3))
        self.h19 = Conv(ch(512), ch(512), 3, 2)
        self.h21 = C2f(ch(512) + ch(1024), ch(1024), n(3))
        self.detect = Detect(nc, (ch(256), ch(512), ch(1024)))

    def forward(self, x):
        x = self.b2(self.b1(self.b0(x)))
        p3 = self.b4(self.b3(x))
        p4 = self.b6(self.b5(p3))
        p5 = self.b9(self.b8(self.b7(p4)))
        h12 = self.h12(torch.cat((self.up(p5), p4), 1))
        h15 = self.h15(torch.cat((self.up(h12), p3), 1))
        h18 = self.h18(torch.cat((self.h16(h15), h12), 1))
        h21 = self.h21(torch.cat((self.h19(h18), p5), 1))
        return self.detect([h15, h18, h21])


def randomize_batchnorm(model, generator):
    """Gives every BatchNorm trained-looking statistics. With the default init every folded
    conv bias is zero, torch's exporter deduplicates them into Identity nodes of one
    initializer, and that graph is not what a trained ultralytics model exports."""
    for m in model.modules():
        if isinstance(m, nn.BatchNorm2d):
            c = m.num_features
            m.running_mean.copy_(torch.randn(c, generator=generator) * 0.1)
            m.running_var.copy_(torch.rand(c, generator=generator) + 0.5)
            m.weight.data.copy_(torch.rand(c, generator=generator) + 0.5)
            m.bias.data.copy_(torch.randn(c, generator=generator) * 0.1)


def inline_constant_identities(path):
    """Replaces `Identity(initializer)` nodes by a copy of the initializer: OpenCV 4.6's
    ONNX importer asserts on an Identity whose input is a constant. Returns the count."""
    try:
        import onnx
    except ImportError:
        return 0
    m = onnx.load(path)
    inits = {i.name: i for i in m.graph.initializer}
    keep, count = [], 0
    for n in m.graph.node:
        if n.op_type == "Identity" and n.input[0] in inits:
            t = onnx.TensorProto()
            t.CopyFrom(inits[n.input[0]])
            t.name = n.output[0]
            m.graph.initializer.append(t)
            count += 1
        else:
            keep.append(n)
    del m.graph.node[:]
    m.graph.node.extend(keep)
    onnx.save(m, path)
    return count


def append_metadata(path, entries):
    """Appends ModelProto.metadata_props (field 14) entries as ultralytics writes them
    (`names` as a dict literal); a repeated field may follow the others in protobuf."""
    def varint(n):
        out = bytearray()
        while True:
            b, n = n & 0x7F, n >> 7
            out.append(b | (0x80 if n else 0))
            if not n:
                return bytes(out)
    with open(path, "ab") as f:
        for key, value in entries.items():
            k, v = key.encode(), value.encode()
            entry = b"\x0a" + varint(len(k)) + k + b"\x12" + varint(len(v)) + v
            f.write(b"\x72" + varint(len(entry)) + entry)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scale", default="n", choices=SCALES)
    ap.add_argument("--imgsz", type=int, default=640)
    ap.add_argument("--nc", type=int, default=80)
    ap.add_argument("--opsets", default="12,13,14,15,16,17")
    ap.add_argument("--out", required=True)
    ap.add_argument("--torchscript", action="store_true")
    ap.add_argument("--raw-head", action="store_true",
                    help="end the graph before DFL/anchors (loads in OpenCV 4.6 DNN)")
    ap.add_argument("--raw", action="store_true", help="no BN randomisation, no graph rewrite")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    torch.manual_seed(0)
    model = YOLOv8(a.scale, a.nc).eval()
    if not a.raw:
        with torch.no_grad():
            randomize_batchnorm(model, torch.Generator().manual_seed(1))
    x = torch.zeros(1, 3, a.imgsz, a.imgsz)
    model.detect.set_input_size(a.imgsz, a.imgsz)
    model.detect.raw_head = a.raw_head
    with torch.no_grad():
        y = model(x)
    params = sum(p.numel() for p in model.parameters())
    print(f"yolov8{a.scale}: {params / 1e6:.2f} M parameters, output {list(y.shape)}")
    for opset in [int(o) for o in a.opsets.split(",") if o]:
        tag = "_rawhead" if a.raw_head else ""
        path = os.path.join(a.out, f"yolov8{a.scale}_{a.imgsz}{tag}_op{opset}.onnx")
        try:
            torch.onnx.export(model, x, path, opset_version=opset, input_names=["images"],
                              output_names=["output0"], do_constant_folding=True)
            rewritten = 0 if a.raw else inline_constant_identities(path)
            meta = {"names": "{" + ", ".join(f"{i}: 'class{i}'" for i in range(a.nc)) + "}",
                    "stride": "32", "imgsz": f"[{a.imgsz}, {a.imgsz}]"}
            if a.raw_head:
                meta["mvtrack_head"] = "dfl"
            append_metadata(path, meta)
            print(f"exported {path} ({rewritten} constant Identity nodes inlined)")
        except Exception as e:  # report every opset's outcome, the evidence is the point
            print(f"opset {opset}: export failed: {e}")
    if a.torchscript:
        path = os.path.join(a.out, f"yolov8{a.scale}_{a.imgsz}.torchscript")
        torch.jit.trace(model, x).save(path)
        print(f"exported {path}")


if __name__ == "__main__":
    main()
