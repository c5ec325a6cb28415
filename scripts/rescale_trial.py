#!/usr/bin/env python3
"""The same trial seen through cameras of another resolution: every detection box of a TSD-layout
trial (`*.yolodetections.yaml`, any YAML layout of [class, [x, y, w, h], confidence]) and every camera's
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
import shutil
import sys

import yaml

import perturbed_runs  # its YAML loader and dumper, and the outputs not copied

INTRINSICS_PX = ("fx", "fy", "cx", "cy", "width_px", "height_px")


def rescale_detections(path, factor):
    """Multiplies every box of the detections file at `path` (rewritten in place, through a
    temporary file) by `factor`; returns the number of boxes."""
    with open(path) as f:
        frames = yaml.load(f, Loader=perturbed_runs.LOADER) or {}
    boxes = 0
    for detections in frames.values():
        for d in detections or []:
            if not (isinstance(d, list) and len(d) >= 2 and isinstance(d[1], list) and len(d[1]) == 4):
                sys.exit(f"rescale_trial: {path}: a detection that is not [class, [x, y, w, h], confidence]: {d!r}")
            d[1] = [round(float(v) * factor, 3) for v in d[1]]
            boxes += 1
    tmp = path.with_suffix(".tmp")
    with open(tmp, "w") as f:
        yaml.dump(frames, f, Dumper=perturbed_runs.DUMPER, default_flow_style=None)
    tmp.replace(path)
    return boxes


def rescale_config(config, factor):
    """Multiplies the pixel intrinsics of every camera of the loaded rig `config` by `factor`
    (in place); returns the number of cameras."""
    cameras = 0
    for camera in config.get("cameras") or []:
        intrinsics = camera.get("intrinsics")
        if not intrinsics:
            continue
        for key in INTRINSICS_PX:
            if key in intrinsics:
                value = float(intrinsics[key]) * factor
                intrinsics[key] = round(value) if key.endswith("_px") else value
        cameras += 1
    return cameras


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
    with open(a.config) as f:
        config = yaml.load(f, Loader=perturbed_runs.LOADER) or {}
    cameras = rescale_config(config, a.factor)
    if cameras == 0:
        sys.exit(f"rescale_trial: {a.config}: no camera with intrinsics")
    shutil.rmtree(a.out, ignore_errors=True)
    shutil.copytree(a.trial, a.out, ignore=shutil.ignore_patterns(*perturbed_runs.OUTPUTS, ".mvtrack"))
    boxes = sum(rescale_detections(a.out / d.name, a.factor) for d in detections)
    with open(a.out / "rig.yaml", "w") as f:
        yaml.dump(config, f, Dumper=perturbed_runs.DUMPER, default_flow_style=None, sort_keys=False)
    print(f"rescale_trial: {boxes} boxes of {len(detections)} cameras and {cameras} cameras' intrinsics x {a.factor:g}")


if __name__ == "__main__":
    main()
