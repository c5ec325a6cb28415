#!/usr/bin/env python3
"""The likeliest white-acceleration density of a constant-velocity model for a set of 3D
trajectories (docs/results.md, "Accelerations from the sequence"): a Kalman filter of each
trajectory's horizontal positions, axis by axis, with the density and the positions' noise
chosen on a grid by the innovations' likelihood. Run on a trial's truth it gives the figure the
tracker's own estimate (tracking.motion.acceleration_from_sequence) is compared with.

  python3 scripts/acceleration_fit.py TRIAL_DIR [--tracks]

TRIAL_DIR holds rig.yaml (its fps) and groundtruth.csv (frame, object_id, x_m, y_m), or with
--tracks the tracker's *.3dtrajetories.csv (tracklet_id). Only runs of consecutive frames of at
least 6 are used. Pure Python: a few minutes for WILDTRACK's truth."""

import argparse
import collections
import csv
import math
import pathlib
import sys

import yaml

DENSITIES = (0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.6, 0.7, 0.85, 1.0, 1.3, 1.6, 2.0)  # m/s²
NOISES = (0.001, 0.002, 0.005, 0.01, 0.02, 0.03, 0.05, 0.08, 0.12)  # m


def runs(path, id_column):
    """Each object's runs of consecutive frames, as lists of (x, y)."""
    by_object = collections.defaultdict(dict)
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            by_object[r[id_column]][int(r["frame"])] = (float(r["x_m"]), float(r["y_m"]))
    out = []
    for positions in by_object.values():
        frames = sorted(positions)
        run = [frames[0]]
        for a, b in zip(frames, frames[1:]):
            if b != a + 1:
                out.append([positions[f] for f in run])
                run = []
            run.append(b)
        out.append([positions[f] for f in run])
    return [r for r in out if len(r) >= 6]


def log_likelihood(trajectories, dt, density, noise):
    """Sum of the innovations' log-likelihoods after each run's first three frames."""
    q2, r2 = density * density, noise * noise
    q00, q01, q11 = q2 * dt ** 3 / 3, q2 * dt ** 2 / 2, q2 * dt
    total = 0.0
    for run in trajectories:
        for axis in (0, 1):
            z = [p[axis] for p in run]
            x0, x1, p00, p01, p11 = z[0], 0.0, r2, 0.0, 4.0
            for k in range(1, len(z)):
                x0 += dt * x1
                p00, p01, p11 = p00 + 2 * dt * p01 + dt * dt * p11 + q00, p01 + dt * p11 + q01, p11 + q11
                s = p00 + r2
                v = z[k] - x0
                if k > 2:
                    total -= 0.5 * (math.log(2 * math.pi * s) + v * v / s)
                k0, k1 = p00 / s, p01 / s
                x0, x1 = x0 + k0 * v, x1 + k1 * v
                p00, p01, p11 = p00 - k0 * p00, p01 - k0 * p01, p11 - k1 * p01
    return total


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("trial", type=pathlib.Path)
    p.add_argument("--tracks", action="store_true", help="fit the tracker's trajectories instead of the truth")
    a = p.parse_args()
    with open(a.trial / "rig.yaml") as f:
        fps = float(yaml.safe_load(f)["fps"])
    if a.tracks:
        found = sorted(a.trial.glob("*.3dtrajetories.csv"))
        if not found:
            sys.exit(f"acceleration_fit: no *.3dtrajetories.csv in {a.trial}")
        path, column = found[0], "tracklet_id"
    else:
        path, column = a.trial / "groundtruth.csv", "object_id"
    trajectories = runs(path, column)
    if not trajectories:
        sys.exit(f"acceleration_fit: {path} has no run of 6 consecutive frames")
    best = max((log_likelihood(trajectories, 1.0 / fps, q, r), q, r) for q in DENSITIES for r in NOISES)
    print(f"{path}: {len(trajectories)} runs at {fps:g} fps: likeliest density {best[1]:.2f} m/s^2, "
          f"position noise {best[2]:.3f} m")


if __name__ == "__main__":
    main()
