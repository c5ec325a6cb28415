#!/usr/bin/python3
"""ultralytics' detection modules (nn/modules/conv.py, block.py, head.py; nn/tasks.py) in plain
torch, as releases 8.3 and 8.4 define them, for scripts/ultralytics_graphs.py. Module tree
and attribute names are ultralytics' own, so an ONNX export gets the same node names
(/model.22/..., /model.10/m/m.0/attn/...). `VERSION[0]` picks the release before a model is
built. Deviation: the attention head count is max(c // 64, 1) (ultralytics: c // 64 in
C2PSA), so that the small test widths keep one head.
"""
import math

import torch
import torch.nn as nn

VERSION = ["8.3"]  # the release being reproduced (set before a model is built)
MAX_DET = 300  # the end-to-end head's k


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


