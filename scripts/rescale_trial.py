#!/usr/bin/env python3
"""The same trial seen through cameras of another resolution: every detection box of a TSD-layout
trial (`*.yolodetections.yaml`, as the TSD publishes them or as `mvtrack convert` writes them) and every camera's
intrinsics (fx, fy, cx, cy, width_px, height_px of a rig config) multiplied by one factor. The
geometry, the detector's misses and false boxes stay; only the pixels change size, as they do
between a 640 x 360 webcam and a 4K one on the same mount. A tracker whose pixel defaults follow
the images (estimated noise, gates in sigmas) gives the same trajectories at every factor.

  scripts/rescale_trial.py TRIAL OUT 3 --config rig.yaml      # rig.yaml: e.g. `mvtrack config show`

OUT receives a copy of TRIAL with the boxes rescaled and OUT/rig.yaml with the intrinsics
rescaled (the distortion coefficients act on normalised coordinates and stay).
"""

import argparse
import pathlib
import re
import shutil
import sys

# A published TSD detections file holds each box as four numbers, one a line: the first after
# the class's "- - " (or on a line of its own), the rest indented by four. mvtrack's compact
# layout (`mvtrack convert`) holds a detection a line: "- [class, [x, y, w, h], confidence]".
BOX_NUMBER = re.compile(r"^(    - |  - - )(-?[0-9.]+(?:[eE][-+]?[0-9]+)?)$")
FLOW_BOX = re.compile(r"^(- \[.*?, \[)([-0-9.eE+, ]+)(\], .*)$")
INTRINSIC = re.compile(r"\b(fx|fy|cx|cy|width_px|height_px): (-?[0-9.]+(?:[eE][-+]?[0-9]+)?)")


def rescale_detections(path, factor):
    """Returns how many numbers were rescaled in the file at `path` (rewritten in place)."""
    lines, count = [], 0
    with open(path) as f:
        for line in f:
            m = BOX_NUMBER.match(line.rstrip("\n"))
            flow = None if m else FLOW_BOX.match(line.rstrip("\n"))
            if m:
                lines.append(f"{m.group(1)}{float(m.group(2)) * factor:.3f}\n")
                count += 1
            elif flow:
                numbers = [float(v) * factor for v in flow.group(2).split(",")]
                lines.append(f"{flow.group(1)}{', '.join(f'{v:.3f}' for v in numbers)}{flow.group(3)}\n")
                count += len(numbers)
            else:
                lines.append(line)
    if count % 4:
        sys.exit(f"rescale_trial: {path}: {count} box numbers, not whole boxes of four (not the TSD layout?)")
    tmp = path.with_suffix(".tmp")
    tmp.write_text("".join(lines))
    tmp.replace(path)
    return count


def rescale_config(text, factor):
    """The config `text` with every `intrinsics:` line's pixel quantities multiplied by `factor`."""
    def scale(m):
        value = float(m.group(2)) * factor
        return f"{m.group(1)}: {round(value) if m.group(1).endswith('_px') else value}"
    out, cameras = [], 0
    for line in text.splitlines(keepends=True):
        if "intrinsics:" in line:
            line = INTRINSIC.sub(scale, line)
            cameras += 1
        out.append(line)
    return "".join(out), cameras


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("trial", type=pathlib.Path)
    p.add_argument("out", type=pathlib.Path)
    p.add_argument("factor", type=float)
    p.add_argument("--config", type=pathlib.Path, required=True, help="the rig config whose intrinsics to rescale")
    a = p.parse_args()
    if not a.factor > 0:
        sys.exit("rescale_trial: the factor must be > 0")
    detections = sorted(a.trial.glob("*.yolodetections.yaml"))
    if not detections:
        sys.exit(f"rescale_trial: {a.trial}: no *.yolodetections.yaml")
    config, cameras = rescale_config(a.config.read_text(), a.factor)
    if cameras == 0:
        sys.exit(f"rescale_trial: {a.config}: no camera intrinsics (flow-style 'intrinsics: {{...}}' lines)")
    shutil.rmtree(a.out, ignore_errors=True)
    shutil.copytree(a.trial, a.out, ignore=shutil.ignore_patterns("*3dtrajetories*", "eval.json", ".mvtrack"))
    boxes = sum(rescale_detections(a.out / d.name, a.factor) for d in detections) // 4
    (a.out / "rig.yaml").write_text(config)
    print(f"rescale_trial: {boxes} boxes of {len(detections)} cameras and {cameras} cameras' intrinsics x {a.factor:g}")


if __name__ == "__main__":
    main()
