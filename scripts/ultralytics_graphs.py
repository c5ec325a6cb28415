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
Deviation (documented): widths are tiny to keep the files small, and the attention head count
is max(c // 64, 1) so that C2PSA has a head at c = 32 (ultralytics: c // 64 at c >= 64).

For each model it also writes `<name>.ref.txt`: ultralytics' predictor result on a fixed
input (tests/data/ultralytics_input.ppm): NMS as ultralytics.utils.ops.non_max_suppression
(conf > 0.2, IoU 0.7, multi_label False, 300 max) for the NMS heads, the conf filter alone for
the end-to-end head; boxes clipped to the image. One line per box: class conf x1 y1 x2 y2.

Usage: /usr/bin/python3 scripts/ultralytics_graphs.py [--out tests/data]
Needs python3-torch and python3-onnx.
"""
import argparse
import math
import os

import onnx
import torch
import torch.nn as nn

VERSION = ["8.3"]  # the release being reproduced (set before a model is built)
NAMES = ["sugar", "cup-coffee", "plate-dinner"]
IMGSZ = 128
CONF, IOU, MAX_DET = 0.2, 0.7, 300
# depth, width, max_channels: the depth of YOLOv8n / YOLO11n and YOLO26n, 1/8 of their width
# (the box branch keeps ultralytics' 4 * reg_max = 64 channels, most of the file size).
SCALE = (0.33, 0.03125, 1024)
SCALE_11 = (0.50, 0.03125, 1024)


def autopad(k, p=None):
    if p is None:
        p = k // 2 if isinstance(k, int) else [x // 2 for x in k]
    return p


class Conv(nn.Module):
    def __init__(self, c1, c2, k=1, s=1, p=None, g=1, act=True):
        super().__init__()
        self.conv = nn.Conv2d(c1, c2, k, s, autopad(k, p), groups=g, bias=False)
        self.bn = nn.BatchNorm2d(c2)
        self.act = nn.SiLU() if act is True else nn.Identity()

    def forward(self, x):
        return self.act(self.bn(self.conv(x)))

    def forward_fuse(self, x):
        return self.act(self.conv(x))


class DWConv(Conv):
    def __init__(self, c1, c2, k=1, s=1, act=True):
        super().__init__(c1, c2, k, s, g=math.gcd(c1, c2), act=act)


class Concat(nn.Module):
    def __init__(self, d=1):
        super().__init__()
        self.d = d

    def forward(self, x):
        return torch.cat(x, self.d)


class Bottleneck(nn.Module):
    def __init__(self, c1, c2, shortcut=True, g=1, k=(3, 3), e=0.5):
        super().__init__()
        c_ = int(c2 * e)
        self.cv1 = Conv(c1, c_, k[0], 1)
        self.cv2 = Conv(c_, c2, k[1], 1, g=g)
        self.add = shortcut and c1 == c2

    def forward(self, x):
        return x + self.cv2(self.cv1(x)) if self.add else self.cv2(self.cv1(x))


class C2f(nn.Module):
    def __init__(self, c1, c2, n=1, shortcut=False, g=1, e=0.5):
        super().__init__()
        self.c = int(c2 * e)
        self.cv1 = Conv(c1, 2 * self.c, 1, 1)
        self.cv2 = Conv((2 + n) * self.c, c2, 1)
        self.m = nn.ModuleList(Bottleneck(self.c, self.c, shortcut, g, k=((3, 3), (3, 3)), e=1.0)
                               for _ in range(n))

    def forward(self, x):  # the exporter's forward_split
        y = list(self.cv1(x).split((self.c, self.c), 1))
        y.extend(m(y[-1]) for m in self.m)
        return self.cv2(torch.cat(y, 1))


class C3(nn.Module):
    def __init__(self, c1, c2, n=1, shortcut=True, g=1, e=0.5):
        super().__init__()
        c_ = int(c2 * e)
        self.cv1 = Conv(c1, c_, 1, 1)
        self.cv2 = Conv(c1, c_, 1, 1)
        self.cv3 = Conv(2 * c_, c2, 1)
        self.m = nn.Sequential(*(Bottleneck(c_, c_, shortcut, g, k=((1, 1), (3, 3)), e=1.0) for _ in range(n)))

    def forward(self, x):
        return self.cv3(torch.cat((self.m(self.cv1(x)), self.cv2(x)), 1))


class C3k(C3):
    def __init__(self, c1, c2, n=1, shortcut=True, g=1, e=0.5, k=3):
        super().__init__(c1, c2, n, shortcut, g, e)
        c_ = int(c2 * e)
        self.m = nn.Sequential(*(Bottleneck(c_, c_, shortcut, g, k=(k, k), e=1.0) for _ in range(n)))


def heads(c):
    return max(c // 64, 1)


class Attention(nn.Module):
    def __init__(self, dim, num_heads=8, attn_ratio=0.5):
        super().__init__()
        self.num_heads = num_heads
        self.head_dim = dim // num_heads
        self.key_dim = int(self.head_dim * attn_ratio)
        self.scale = self.key_dim ** -0.5
        h = dim + self.key_dim * num_heads * 2
        self.qkv = Conv(dim, h, 1, act=False)
        self.proj = Conv(dim, dim, 1, act=False)
        self.pe = Conv(dim, dim, 3, 1, g=dim, act=False)

    def forward(self, x):
        B, C, H, W = x.shape
        N = H * W
        qkv = self.qkv(x)
        q, k, v = qkv.view(B, self.num_heads, self.key_dim * 2 + self.head_dim, N).split(
            [self.key_dim, self.key_dim, self.head_dim], dim=2)
        attn = (q.transpose(-2, -1) @ k) * self.scale
        attn = attn.softmax(dim=-1)
        x = (v @ attn.transpose(-2, -1)).view(B, C, H, W) + self.pe(v.reshape(B, C, H, W))
        return self.proj(x)


class PSABlock(nn.Module):
    def __init__(self, c, attn_ratio=0.5, num_heads=4, shortcut=True):
        super().__init__()
        self.attn = Attention(c, attn_ratio=attn_ratio, num_heads=num_heads)
        self.ffn = nn.Sequential(Conv(c, c * 2, 1), Conv(c * 2, c, 1, act=False))
        self.add = shortcut

    def forward(self, x):
        x = x + self.attn(x) if self.add else self.attn(x)
        return x + self.ffn(x) if self.add else self.ffn(x)


class C2PSA(nn.Module):
    def __init__(self, c1, c2, n=1, e=0.5):
        super().__init__()
        self.c = int(c1 * e)
        self.cv1 = Conv(c1, 2 * self.c, 1, 1)
        self.cv2 = Conv(2 * self.c, c1, 1)
        self.m = nn.Sequential(*(PSABlock(self.c, attn_ratio=0.5, num_heads=heads(self.c)) for _ in range(n)))

    def forward(self, x):
        a, b = self.cv1(x).split((self.c, self.c), dim=1)
        return self.cv2(torch.cat((a, self.m(b)), 1))


class C3k2(C2f):
    def __init__(self, c1, c2, n=1, c3k=False, e=0.5, attn=False, g=1, shortcut=True):
        super().__init__(c1, c2, n, shortcut, g, e)
        self.m = nn.ModuleList(
            nn.Sequential(Bottleneck(self.c, self.c, shortcut, g),
                          PSABlock(self.c, attn_ratio=0.5, num_heads=heads(self.c)))
            if attn else C3k(self.c, self.c, 2, shortcut, g) if c3k else Bottleneck(self.c, self.c, shortcut, g)
            for _ in range(n))


class SPPF(nn.Module):
    def __init__(self, c1, c2, k=5, n=3, shortcut=False):
        super().__init__()
        c_ = c1 // 2
        # 8.4 dropped the activation of cv1 (all models); 8.3 has it.
        self.cv1 = Conv(c1, c_, 1, 1, act=VERSION[0] != "8.4")
        self.cv2 = Conv(c_ * (n + 1), c2, 1, 1)
        self.m = nn.MaxPool2d(kernel_size=k, stride=1, padding=k // 2)
        self.n = n
        self.add = shortcut and c1 == c2

    def forward(self, x):
        y = [self.cv1(x)]
        y.extend(self.m(y[-1]) for _ in range(getattr(self, "n", 3)))
        y = self.cv2(torch.cat(y, 1))
        return y + x if getattr(self, "add", False) else y


class DFL(nn.Module):
    def __init__(self, c1=16):
        super().__init__()
        self.conv = nn.Conv2d(c1, 1, 1, bias=False).requires_grad_(False)
        self.conv.weight.data[:] = nn.Parameter(torch.arange(c1, dtype=torch.float).view(1, c1, 1, 1))
        self.c1 = c1

    def forward(self, x):
        b, _, a = x.shape
        return self.conv(x.view(b, 4, self.c1, a).transpose(2, 1).softmax(1)).view(b, 4, a)


def make_anchors(feats, strides, offset=0.5):
    points, stride_tensor = [], []
    for i, stride in enumerate(strides):
        h, w = feats[i].shape[2:]
        sx = torch.arange(end=w, dtype=torch.float) + offset
        sy = torch.arange(end=h, dtype=torch.float) + offset
        sy, sx = torch.meshgrid(sy, sx, indexing="ij")
        points.append(torch.stack((sx, sy), -1).view(-1, 2))
        stride_tensor.append(torch.full((h * w, 1), stride, dtype=torch.float))
    return torch.cat(points), torch.cat(stride_tensor)


def dist2bbox(distance, anchor_points, xywh=True, dim=-1):
    lt, rb = distance.chunk(2, dim)
    x1y1, x2y2 = anchor_points - lt, anchor_points + rb
    if xywh:
        return torch.cat(((x1y1 + x2y2) / 2, x2y2 - x1y1), dim)
    return torch.cat((x1y1, x2y2), dim)


class Detect(nn.Module):
    """Both versions' Detect: `version` "8.3" or "8.4" picks the forward of that release."""

    def __init__(self, nc, ch, version, legacy, reg_max=16, end2end=False):
        super().__init__()
        self.version, self.legacy = version, legacy
        self.nc, self.nl, self.reg_max = nc, len(ch), reg_max
        self.no = nc + reg_max * 4
        self.stride = torch.tensor([8.0, 16.0, 32.0])
        self.shape, self.max_det, self.end2end = None, MAX_DET, end2end
        c2, c3 = max((16, ch[0] // 4, reg_max * 4)), max(ch[0], min(nc, 100))
        self.cv2 = nn.ModuleList(nn.Sequential(Conv(x, c2, 3), Conv(c2, c2, 3), nn.Conv2d(c2, 4 * reg_max, 1))
                                 for x in ch)
        self.cv3 = (nn.ModuleList(nn.Sequential(Conv(x, c3, 3), Conv(c3, c3, 3), nn.Conv2d(c3, nc, 1)) for x in ch)
                    if legacy else
                    nn.ModuleList(nn.Sequential(nn.Sequential(DWConv(x, x, 3), Conv(x, c3, 1)),
                                                nn.Sequential(DWConv(c3, c3, 3), Conv(c3, c3, 1)),
                                                nn.Conv2d(c3, nc, 1)) for x in ch))
        self.dfl = DFL(reg_max) if reg_max > 1 else nn.Identity()
        if end2end:
            import copy
            self.one2one_cv2 = copy.deepcopy(self.cv2)
            self.one2one_cv3 = copy.deepcopy(self.cv3)

    def bias_init(self):
        pairs = [(self.cv2, self.cv3)] + ([(self.one2one_cv2, self.one2one_cv3)] if self.end2end else [])
        for box, cls in pairs:
            for a, b, s in zip(box, cls, self.stride):
                a[-1].bias.data[:] = 2.0
                b[-1].bias.data[: self.nc] = math.log(5 / self.nc / (640 / s) ** 2)

    def _anchors(self, feats):
        if self.shape != feats[0].shape:
            self.anchors, self.strides = (a.transpose(0, 1) for a in make_anchors(feats, self.stride, 0.5))
            self.shape = feats[0].shape

    def forward(self, x):
        return self.forward_83(x) if self.version == "8.3" else self.forward_84(x)

    # ultralytics 8.3.x Detect.forward + _inference
    def forward_83(self, x):
        for i in range(self.nl):
            x[i] = torch.cat((self.cv2[i](x[i]), self.cv3[i](x[i])), 1)
        shape = x[0].shape
        x_cat = torch.cat([xi.view(shape[0], self.no, -1) for xi in x], 2)
        self._anchors(x)
        box, cls = x_cat.split((self.reg_max * 4, self.nc), 1)
        dbox = dist2bbox(self.dfl(box), self.anchors.unsqueeze(0), xywh=True, dim=1) * self.strides
        return torch.cat((dbox, cls.sigmoid()), 1)

    # ultralytics 8.4.x Detect.forward_head + _inference (+ postprocess for end2end)
    def forward_head(self, x, box_head, cls_head):
        bs = x[0].shape[0]
        boxes = torch.cat([box_head[i](x[i]).view(bs, 4 * self.reg_max, -1) for i in range(self.nl)], dim=-1)
        scores = torch.cat([cls_head[i](x[i]).view(bs, self.nc, -1) for i in range(self.nl)], dim=-1)
        return dict(boxes=boxes, scores=scores, feats=x)

    def forward_84(self, x):
        if self.end2end:  # fused: the one2many head is gone
            preds = self.forward_head([xi.detach() for xi in x], self.one2one_cv2, self.one2one_cv3)
        else:
            preds = self.forward_head(x, self.cv2, self.cv3)
        self._anchors(preds["feats"])
        dbox = dist2bbox(self.dfl(preds["boxes"]), self.anchors.unsqueeze(0),
                         xywh=not self.end2end, dim=1) * self.strides
        y = torch.cat((dbox, preds["scores"].sigmoid()), 1)
        return self.postprocess(y.permute(0, 2, 1)) if self.end2end else y

    def postprocess(self, preds):
        boxes, scores = preds.split([4, self.nc], dim=-1)
        scores, conf, idx = self.get_topk_index(scores, self.max_det)
        boxes = boxes.gather(dim=1, index=idx.repeat(1, 1, 4))
        return torch.cat([boxes, scores, conf], dim=-1)

    def get_topk_index(self, scores, max_det):
        batch_size, anchors, nc = scores.shape
        k = max_det
        ori_index = scores.max(dim=-1)[0].topk(k)[1].unsqueeze(-1)
        scores = scores.gather(dim=1, index=ori_index.repeat(1, 1, nc))
        scores, index = scores.flatten(1).topk(k)
        idx = ori_index[torch.arange(batch_size)[..., None], index // nc]
        return scores[..., None], (index % nc)[..., None].float(), idx


# (from, repeats, module, args) as in ultralytics/cfg/models/{v8/yolov8,11/yolo11,26/yolo26}.yaml
YOLOV8 = [(-1, 1, Conv, [64, 3, 2]), (-1, 1, Conv, [128, 3, 2]), (-1, 3, C2f, [128, True]),
          (-1, 1, Conv, [256, 3, 2]), (-1, 6, C2f, [256, True]), (-1, 1, Conv, [512, 3, 2]),
          (-1, 6, C2f, [512, True]), (-1, 1, Conv, [1024, 3, 2]), (-1, 3, C2f, [1024, True]),
          (-1, 1, SPPF, [1024, 5]),
          (-1, 1, "up", []), ([-1, 6], 1, Concat, [1]), (-1, 3, C2f, [512]),
          (-1, 1, "up", []), ([-1, 4], 1, Concat, [1]), (-1, 3, C2f, [256]),
          (-1, 1, Conv, [256, 3, 2]), ([-1, 12], 1, Concat, [1]), (-1, 3, C2f, [512]),
          (-1, 1, Conv, [512, 3, 2]), ([-1, 9], 1, Concat, [1]), (-1, 3, C2f, [1024]),
          ([15, 18, 21], 1, Detect, [])]
YOLO11 = [(-1, 1, Conv, [64, 3, 2]), (-1, 1, Conv, [128, 3, 2]), (-1, 2, C3k2, [256, False, 0.25]),
          (-1, 1, Conv, [256, 3, 2]), (-1, 2, C3k2, [512, False, 0.25]), (-1, 1, Conv, [512, 3, 2]),
          (-1, 2, C3k2, [512, True]), (-1, 1, Conv, [1024, 3, 2]), (-1, 2, C3k2, [1024, True]),
          (-1, 1, SPPF, [1024, 5]), (-1, 2, C2PSA, [1024]),
          (-1, 1, "up", []), ([-1, 6], 1, Concat, [1]), (-1, 2, C3k2, [512, False]),
          (-1, 1, "up", []), ([-1, 4], 1, Concat, [1]), (-1, 2, C3k2, [256, False]),
          (-1, 1, Conv, [256, 3, 2]), ([-1, 13], 1, Concat, [1]), (-1, 2, C3k2, [512, False]),
          (-1, 1, Conv, [512, 3, 2]), ([-1, 10], 1, Concat, [1]), (-1, 2, C3k2, [1024, True]),
          ([16, 19, 22], 1, Detect, [])]
YOLO26 = YOLO11[:9] + [(-1, 1, SPPF, [1024, 5, 3, True]), (-1, 2, C2PSA, [1024]),
                       (-1, 1, "up", []), ([-1, 6], 1, Concat, [1]), (-1, 2, C3k2, [512, True]),
                       (-1, 1, "up", []), ([-1, 4], 1, Concat, [1]), (-1, 2, C3k2, [256, True]),
                       (-1, 1, Conv, [256, 3, 2]), ([-1, 13], 1, Concat, [1]), (-1, 2, C3k2, [512, True]),
                       (-1, 1, Conv, [512, 3, 2]), ([-1, 10], 1, Concat, [1]),
                       (-1, 1, C3k2, [1024, True, 0.5, True]), ([16, 19, 22], 1, Detect, [])]


class DetectionModel(nn.Module):
    """tasks.py parse_model + BaseModel._predict_once: layers in self.model (nn.Sequential)."""

    def __init__(self, cfg, scale, nc, version, reg_max=16, end2end=False):
        super().__init__()
        depth, width, max_channels = scale
        legacy = cfg is YOLOV8
        ch, layers, self.save = [3], [], set()
        for i, (f, n, m, args) in enumerate(cfg):
            n = max(round(n * depth), 1) if n > 1 else n
            if m in (Conv, C2f, C3k2, SPPF, C2PSA):
                c1, c2 = ch[f], int(math.ceil(min(args[0], max_channels) * width / 8) * 8)
                args = [c1, c2, *args[1:]]
                if m in (C2f, C3k2, C2PSA):
                    args.insert(2, n)
                    n = 1
                layer = m(*args)
            elif m == "up":
                c2, layer = ch[f], nn.Upsample(None, 2, "nearest")
            elif m is Concat:
                c2, layer = sum(ch[x] for x in f), Concat(*args)
            else:
                c2, layer = None, Detect(nc, [ch[x] for x in f], version, legacy, reg_max, end2end)
            layer.f, layer.i = f, i
            self.save.update(x % i for x in ([f] if isinstance(f, int) else f) if x != -1)
            layers.append(layer)
            if i == 0:
                ch = []
            ch.append(c2)
        self.model = nn.Sequential(*layers)
        self.model[-1].bias_init()

    def forward(self, x):
        y = []
        for m in self.model:
            if m.f != -1:
                x = y[m.f] if isinstance(m.f, int) else [x if j == -1 else y[j] for j in m.f]
            x = m(x)
            y.append(x if m.i in self.save else None)
        return x

    def fuse(self):
        for m in self.model.modules():
            if isinstance(m, Conv) and hasattr(m, "bn"):
                m.conv = fuse_conv_and_bn(m.conv, m.bn)
                delattr(m, "bn")
                m.forward = m.forward_fuse
        det = self.model[-1]
        if det.end2end:
            det.cv2 = det.cv3 = None
        return self


def fuse_conv_and_bn(conv, bn):
    fused = nn.Conv2d(conv.in_channels, conv.out_channels, conv.kernel_size, conv.stride, conv.padding,
                      conv.dilation, conv.groups, bias=True).requires_grad_(False)
    w_conv = conv.weight.view(conv.out_channels, -1)
    w_bn = torch.diag(bn.weight.div(torch.sqrt(bn.eps + bn.running_var)))
    fused.weight.copy_(torch.mm(w_bn, w_conv).view(fused.weight.shape))
    b_conv = torch.zeros(conv.weight.shape[0]) if conv.bias is None else conv.bias
    b_bn = bn.bias - bn.weight.mul(bn.running_mean).div(torch.sqrt(bn.running_var + bn.eps))
    fused.bias.copy_(torch.mm(w_bn, b_conv.reshape(-1, 1)).reshape(-1) + b_bn)
    return fused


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
        im = fixed_input(640, 640).float().unsqueeze(0) / 255.0
        v8n, v11n = (SCALE[0], 0.25, 1024), (SCALE_11[0], 0.25, 1024)
        export("ultralytics83_yolov8n_640", YOLOV8, v8n, "8.3", a.out, im, with_reference=False)
        export("ultralytics84_yolo11n_640", YOLO11, v11n, "8.4", a.out, im, title="YOLO11n",
               with_reference=False)
        export("ultralytics84_yolo26n_640", YOLO26, v11n, "8.4", a.out, im, reg_max=1, end2end=True,
               title="YOLO26n", with_reference=False)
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
