#!/usr/bin/python3
"""ultralytics' detection models (YOLOv8, YOLO11, YOLO26) in plain torch, exported to ONNX the
way `yolo export format=onnx opset=17 simplify=False` does, so that mvtrack's loader meets the
graph a user hands it: same module tree (node names /model.22/..., /model.10/m/m.0/attn/...),
same forward code per ultralytics version, same export settings, same metadata.

What is reproduced, and from which ultralytics code:
  * nn/modules/conv.py Conv (Conv2d + BN + SiLU), DWConv, Concat; block.py Bottleneck, C2f (the
    exporter swaps in forward_split: one Split node with a constant `split` input), C3k, C3k2
    (YOLO26: attn=True -> Bottleneck + PSABlock), SPPF (YOLO26: n=3, shortcut), C2PSA,
    PSABlock and Attention ((q^T k) * scale: a MatMul followed by a constant Mul, then the
    [key, key, head] Split of the qkv conv);
  * head.py Detect: 8.3 concatenates box and class logits per level and then over levels
    ([1, 64+nc, N] "Concat_3", then Split); 8.4 (forward_head) concatenates box logits
    [1, 4*reg_max, N] and class logits [1, nc, N] separately; YOLO26 (8.4, end2end, reg_max 1)
    decodes the one2one head to xyxy and selects with TopK -> [1, 300, 6];
  * tasks.py parse_model scaling (depth, width, max_channels), legacy cv3 for v8, bias_init;
  * exporter: model.fuse() (BN folded into conv; untrained BN gives all-zero biases that torch
    deduplicates into Identity(initializer) nodes), anchors made in a dry run (constants),
    opset 17, input `images` [1, 3, H, W], output `output0`, metadata as str(value).
The modules are in scripts/ultralytics_modules.py. Deviation (documented): widths are tiny to
keep the files small, and the attention head count is max(c // 64, 1) so that C2PSA has a
head at c = 16 (ultralytics: c // 64 at c >= 64).

For each model it also writes `<name>.ref.txt`: ultralytics' predictor result on a fixed
input (tests/data/ultralytics_input.ppm): NMS as ultralytics.utils.ops.non_max_suppression
(conf > 0.2, IoU 0.7, multi_label False, 300 max) for the NMS heads, the conf filter alone for
the end-to-end head; boxes clipped to the image. One line per box: class conf x1 y1 x2 y2.

Usage: /usr/bin/python3 scripts/ultralytics_graphs.py [--out tests/data]
       /usr/bin/python3 scripts/ultralytics_graphs.py --bench --out DIR   (n-scale, 640 px)
Needs python3-torch and python3-onnx.
"""
import argparse
import os

import onnx
import torch
import torch.nn as nn

from ultralytics_modules import MAX_DET, VERSION, YOLO11, YOLO26, YOLOV8, DetectionModel

NAMES = ["sugar", "cup-coffee", "plate-dinner"]
IMGSZ = 128
CONF, IOU = 0.2, 0.7  # the predictor's defaults mvtrack's rig config uses too
# depth, width, max_channels: the depth of YOLOv8n / YOLO11n and YOLO26n, 1/8 of their width
# (the box branch keeps ultralytics' 4 * reg_max = 64 channels, most of the file size).
SCALE = (0.33, 0.03125, 1024)
SCALE_11 = (0.50, 0.03125, 1024)


def fixed_input(h, w):
    """A deterministic RGB image: smooth colour gradients with a few solid rectangles."""
    yy, xx = torch.meshgrid(torch.arange(h, dtype=torch.float), torch.arange(w, dtype=torch.float), indexing="ij")
    img = torch.stack((0.5 + 0.5 * torch.sin(xx / 9.0), 0.5 + 0.5 * torch.cos(yy / 13.0),
                       0.5 + 0.5 * torch.sin((xx + yy) / 17.0)))
    for (y0, x0, y1, x1, c) in [(10, 12, 50, 60, (1.0, 0.1, 0.1)), (70, 20, 120, 64, (0.1, 0.9, 0.2)),
                                (30, 80, 100, 120, (0.2, 0.2, 1.0))]:
        for k in range(3):
            img[k, y0:y1, x0:x1] = c[k]
    return (img * 255).round().clamp(0, 255).to(torch.uint8)  # 3 x H x W, RGB


def write_ppm(path, rgb):
    h, w = rgb.shape[1:]
    with open(path, "wb") as f:
        f.write(f"P6\n{w} {h}\n255\n".encode())
        f.write(rgb.permute(1, 2, 0).contiguous().numpy().tobytes())


def nms_reference(out):
    """ultralytics.utils.ops.non_max_suppression for one image, multi_label=False."""
    pred = out[0].T  # N x (4 + nc): cx, cy, w, h, class scores
    conf, cls = pred[:, 4:].max(1)
    keep = conf > CONF
    box, conf, cls = pred[keep, :4], conf[keep], cls[keep]
    xyxy = torch.cat((box[:, :2] - box[:, 2:] / 2, box[:, :2] + box[:, 2:] / 2), 1)
    order = conf.argsort(descending=True)
    kept = []
    for i in order.tolist():
        ok = True
        for j in kept:
            if cls[i] != cls[j]:
                continue
            lt = torch.max(xyxy[i, :2], xyxy[j, :2])
            rb = torch.min(xyxy[i, 2:], xyxy[j, 2:])
            inter = (rb - lt).clamp(min=0).prod()
            area = lambda b: (b[2] - b[0]) * (b[3] - b[1])
            if inter / (area(xyxy[i]) + area(xyxy[j]) - inter) > IOU:
                ok = False
                break
        if ok:
            kept.append(i)
        if len(kept) == MAX_DET:
            break
    return [(int(cls[i]), float(conf[i]), *xyxy[i].tolist()) for i in kept]


def e2e_reference(out):
    """The end-to-end head's predictor: boxes above the confidence, no NMS."""
    return [(int(r[5]), float(r[4]), *r[:4].tolist()) for r in out[0] if r[4] > CONF]


def write_reference(path, boxes, w, h):
    with open(path, "w") as f:
        f.write("# class conf x1 y1 x2 y2 (input pixels, clipped to the image)\n")
        for c, conf, x1, y1, x2, y2 in boxes:
            x1, x2 = (min(max(v, 0.0), w) for v in (x1, x2))
            y1, y2 = (min(max(v, 0.0), h) for v in (y1, y2))
            f.write(f"{c} {conf:.6f} {x1:.4f} {y1:.4f} {x2:.4f} {y2:.4f}\n")


def normalise_weights(model, im):
    """LSUV: conv by conv in execution order, weights scaled to unit output spread."""
    convs = [m for m in model.modules() if isinstance(m, nn.Conv2d) and m.weight.requires_grad]
    order, spread = [], {}

    def hook(mod, inputs, output):
        spread[mod] = float(output.std())
        if mod not in order:
            order.append(mod)
    hooks = [c.register_forward_hook(hook) for c in convs]
    model.model[-1].shape = None
    model(im)
    for c in list(order):  # the unused one2many head of YOLO26 never runs
        model.model[-1].shape = None
        model(im)
        if spread[c] > 1e-8:
            c.weight.data /= spread[c]
    for h in hooks:
        h.remove()


def tune_class_bias(model, im, target):
    """Untrained heads (bias_init) detect nothing; shifts the class biases so that about
    `target` (anchor, class) pairs score above CONF, as a trained model's would."""
    det = model.model[-1]
    convs = [s[-1] for s in (det.one2one_cv3 if det.end2end else det.cv3)]
    base = [c.bias.data.clone() for c in convs]
    lo, hi = -20.0, 20.0
    for _ in range(30):
        mid = (lo + hi) / 2
        for c, b in zip(convs, base):
            c.bias.data = b + mid
        det.shape = None
        y = model(im)
        scores = y[0, :, 4] if det.end2end else y[0, 4:]
        n = int((scores > CONF).sum())
        lo, hi = (mid, hi) if n < target else (lo, mid)
    # The bisection leaves one score on the threshold, where float rounding of another
    # runtime decides; step on until every score is clear of it by 1e-3.
    for step in range(1, 100):
        for c, b in zip(convs, base):
            c.bias.data = b + hi + 0.01 * step
        det.shape = None
        y = model(im)
        scores = y[0, :, 4] if det.end2end else y[0, 4:].max(0)[0]
        if float((scores - CONF).abs().min()) > 1e-3:
            break
    det.shape = None


META_COMMON = {"description": "Ultralytics {} model trained on tsd.yaml", "author": "Ultralytics",
               "license": "AGPL-3.0 License (https://ultralytics.com/license)",
               "docs": "https://docs.ultralytics.com", "stride": 32, "task": "detect", "batch": 1}


def export(name, cfg, scale, version, out_dir, im, reg_max=16, end2end=False, title="YOLOv8n",
           with_reference=True):
    VERSION[0] = version
    torch.manual_seed(0)
    model = DetectionModel(cfg, scale, len(NAMES), version, reg_max, end2end).eval()
    # Features must reach the head (torch's default init lets them fade to nothing over 20
    # layers): every conv's weights are scaled so that its output has unit spread on the
    # input (LSUV). BatchNorm stays untrained: its folded biases are all zero, which gives
    # the exported graph its Identity(initializer) nodes.
    with torch.no_grad():
        normalise_weights(model, im)
        if reg_max > 1:  # favour short distances as a trained head does (boxes of 1-4 strides)
            det = model.model[-1]
            for box in det.cv2:
                box[-1].bias.data = 2.0 - 0.6 * torch.arange(reg_max, dtype=torch.float).repeat(4)
    with torch.no_grad():
        model.fuse()
        tune_class_bias(model, im, 60)
        for _ in range(2):  # the exporter's dry run: anchors become constants
            y = model(im)
    path = os.path.join(out_dir, name + ".onnx")
    torch.onnx.export(model, im, path, verbose=False, opset_version=17, do_constant_folding=True,
                      input_names=["images"], output_names=["output0"], dynamic_axes=None)
    m = onnx.load(path)
    meta = dict(META_COMMON, description=META_COMMON["description"].format(title),
                date="2026-12-16T00:00:00", version=f"{version}.0",
                imgsz=list(im.shape[2:]), names={i: n for i, n in enumerate(NAMES)},
                args={"batch": 1, "half": False, "dynamic": False, "simplify": False, "opset": 17,
                      "nms": False}, channels=3)
    if version == "8.4":
        meta["end2end"] = end2end
    for k, v in meta.items():
        e = m.metadata_props.add()
        e.key, e.value = k, str(v)
    onnx.save(m, path)
    boxes = e2e_reference(y) if end2end else nms_reference(y)
    if with_reference:
        write_reference(os.path.join(out_dir, name + ".ref.txt"), boxes, im.shape[3], im.shape[2])
    ops = {}
    for n in m.graph.node:
        ops[n.op_type] = ops.get(n.op_type, 0) + 1
    print(f"{path}: {os.path.getsize(path) // 1024} kB, output {list(y.shape)}, {len(boxes)} reference "
          f"boxes, {ops.get('Identity', 0)} Identity, {ops.get('Split', 0)} Split, {ops.get('TopK', 0)} TopK")


class AmbiguousHead(nn.Module):
    """A graph cut by hand before the decode, metadata lost: [1, 67, 336] fits both the
    [1, 4+63, N] and the [1, 64+3, N] layout."""

    def __init__(self):
        super().__init__()
        self.head = nn.Conv2d(3, 67, 1)

    def forward(self, x):
        levels = [self.head(nn.functional.avg_pool2d(x, s, s)).view(1, 67, -1) for s in (8, 16, 32)]
        return torch.cat(levels, 2)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default="tests/data")
    ap.add_argument("--bench", action="store_true",
                    help="full n-scale width at 640 px, no references (bench/detection_benchmark)")
    a = ap.parse_args()
    if a.bench:  # YOLOv8n / YOLO11n / YOLO26n as ultralytics builds them (width 0.25)
        rgb = fixed_input(640, 640)
        write_ppm(os.path.join(a.out, "ultralytics_input_640.ppm"), rgb)
        im = rgb.float().unsqueeze(0) / 255.0
        v8n, v11n = (SCALE[0], 0.25, 1024), (SCALE_11[0], 0.25, 1024)
        export("ultralytics83_yolov8n_640", YOLOV8, v8n, "8.3", a.out, im, with_reference=True)
        export("ultralytics84_yolo11n_640", YOLO11, v11n, "8.4", a.out, im, title="YOLO11n",
               with_reference=True)
        export("ultralytics84_yolo26n_640", YOLO26, v11n, "8.4", a.out, im, reg_max=1, end2end=True,
               title="YOLO26n", with_reference=True)
        return
    rgb = fixed_input(IMGSZ, IMGSZ)
    write_ppm(os.path.join(a.out, "ultralytics_input.ppm"), rgb)
    im = rgb.float().unsqueeze(0) / 255.0
    for version in ("8.3", "8.4"):
        v = version.replace(".", "")
        export(f"ultralytics{v}_yolov8", YOLOV8, SCALE, version, a.out, im, title="YOLOv8n")
        export(f"ultralytics{v}_yolo11", YOLO11, SCALE_11, version, a.out, im, title="YOLO11n")
    export("ultralytics84_yolo26", YOLO26, SCALE_11, "8.4", a.out, im, reg_max=1, end2end=True,
           title="YOLO26n")
    torch.manual_seed(0)
    path = os.path.join(a.out, "ambiguous_layout.onnx")
    torch.onnx.export(AmbiguousHead().eval(), im, path, opset_version=17, input_names=["images"],
                      output_names=["output0"])
    print(f"{path}: {os.path.getsize(path) // 1024} kB")


if __name__ == "__main__":
    main()
