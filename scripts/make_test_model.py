#!/usr/bin/python3
"""Builds tests/data/tiny_yolo_v8.onnx: a YOLOv8-layout detector whose output is known.

Input [1, 3, 96, 160] (RGB in [0, 1], static). Output [1, 6, 315] in the v8 layout
(cx, cy, w, h, score of class 0, score of class 1) for the 20x12 + 10x6 + 5x3 anchors of
strides 8, 16, 32. The stride-8 and stride-16 candidates are all zero; each 32x32 cell
(row i, column j) of the input gives one stride-32 candidate:
  cx = 32 * (j + 0.5), cy = 32 * (i + 0.5), w = h = 32 + 64 * mean(G),
  score(class 0) = mean(R), score(class 1) = mean(B)      (means over the cell).
So a cell filled with pure red is a class-0 box of 32x32 px with confidence 1, and black is
no detection. The metadata carries ultralytics' `names` dict.

Usage: /usr/bin/python3 scripts/make_test_model.py [--out tests/data/tiny_yolo_v8.onnx]
Needs python3-torch; python3-onnx is not needed (metadata is appended as raw protobuf).
"""
import argparse

import torch
import torch.nn as nn

NAMES = "{0: 'sugar', 1: 'cup-coffee'}"
H, W, CELL = 96, 160, 32


class TinyYolo(nn.Module):
    def __init__(self):
        super().__init__()
        self.pool = nn.AvgPool2d(CELL, CELL)
        self.head = nn.Conv2d(3, 6, 1, bias=True)
        w = torch.zeros(6, 3, 1, 1)
        b = torch.zeros(6)
        w[2, 1] = 64.0  # w from mean G
        w[3, 1] = 64.0  # h from mean G
        b[2] = b[3] = 32.0
        w[4, 0] = 1.0  # class 0 from mean R
        w[5, 2] = 1.0  # class 1 from mean B
        self.head.weight.data.copy_(w)
        self.head.bias.data.copy_(b)
        rows, cols = H // CELL, W // CELL
        grid = torch.zeros(1, 6, rows, cols)
        for i in range(rows):
            for j in range(cols):
                grid[0, 0, i, j] = CELL * (j + 0.5)
                grid[0, 1, i, j] = CELL * (i + 0.5)
        self.register_buffer("grid", grid)
        n_fine = (H // 8) * (W // 8) + (H // 16) * (W // 16)
        self.register_buffer("fine", torch.zeros(1, 6, n_fine))

    def forward(self, x):
        y = self.head(self.pool(x)) + self.grid
        return torch.cat((self.fine, y.reshape(1, 6, -1)), 2)


def varint(n):
    out = bytearray()
    while True:
        b = n & 0x7F
        n >>= 7
        out.append(b | (0x80 if n else 0))
        if not n:
            return bytes(out)


def metadata_entry(key, value):
    """ModelProto.metadata_props (field 14) holding StringStringEntryProto{key=1, value=2}.
    Protobuf allows a repeated field after the others, so appending it is a valid edit."""
    k, v = key.encode(), value.encode()
    entry = b"\x0a" + varint(len(k)) + k + b"\x12" + varint(len(v)) + v
    return b"\x72" + varint(len(entry)) + entry


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default="tests/data/tiny_yolo_v8.onnx")
    a = ap.parse_args()
    model = TinyYolo().eval()
    x = torch.zeros(1, 3, H, W)
    x[0, 0, 32:64, 64:96] = 1.0  # a red cell at row 1, column 2
    with torch.no_grad():
        y = model(x)
    assert list(y.shape) == [1, 6, 315], y.shape
    assert abs(float(y[0, 4, 300 + 7]) - 1.0) < 1e-6
    torch.onnx.export(model, x, a.out, opset_version=12, input_names=["images"],
                      output_names=["output0"], do_constant_folding=True)
    with open(a.out, "ab") as f:
        f.write(metadata_entry("names", NAMES))
        f.write(metadata_entry("stride", "32"))
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
