#!/usr/bin/env python3
"""acceleration_fit.py finds the density its trajectories were made with: walkers whose
velocity is a random walk of 0.3 and of 0.7 m/s² per axis, measured at 4 fps with 3 cm noise,
come back within one grid step, and a trial without truth ends with a message.
Usage: acceleration_fit_test.py"""

import math
import pathlib
import random
import re
import subprocess
import sys
import tempfile

SCRIPT = pathlib.Path(__file__).resolve().parent / "acceleration_fit.py"


def expect(condition, message):
    if not condition:
        print("FAILED:", message)
        sys.exit(1)


def write_trial(folder, density, seed):
    rng = random.Random(seed)
    dt = 0.25
    (folder / "rig.yaml").write_text("fps: 4\n")
    lines = ["frame,object_id,class,x_m,y_m,z_m,num_cameras"]
    for obj in range(8):
        p, v = [0.0, 0.0], [0.0, 0.0]
        for frame in range(120):
            lines.append(f"{frame},{obj},person,{p[0] + rng.gauss(0, 0.03):.5f},{p[1] + rng.gauss(0, 0.03):.5f},0.9,4")
            for axis in (0, 1):
                a, b = rng.gauss(0, 1), rng.gauss(0, 1)
                dp = density * math.sqrt(dt ** 3 / 3) * a
                dv = density * (dt * dt / 2 / math.sqrt(dt ** 3 / 3) * a + math.sqrt(dt) / 2 * b)
                p[axis] += v[axis] * dt + dp
                v[axis] += dv
    (folder / "groundtruth.csv").write_text("\n".join(lines) + "\n")


def main():
    with tempfile.TemporaryDirectory() as tmp:
        for density, allowed in ((0.3, (0.25, 0.3, 0.35)), (0.7, (0.6, 0.7, 0.85))):
            trial = pathlib.Path(tmp) / f"d{density}"
            trial.mkdir()
            write_trial(trial, density, 5)
            r = subprocess.run([sys.executable, str(SCRIPT), str(trial)], capture_output=True, text=True)
            expect(r.returncode == 0, f"exit {r.returncode}: {r.stderr}")
            found = float(re.search(r"likeliest density ([0-9.]+)", r.stdout).group(1))
            expect(found in allowed, f"density {density}: found {found} ({r.stdout.strip()})")
        empty = pathlib.Path(tmp) / "empty"
        empty.mkdir()
        (empty / "rig.yaml").write_text("fps: 4\n")
        r = subprocess.run([sys.executable, str(SCRIPT), str(empty), "--tracks"], capture_output=True, text=True)
        expect(r.returncode != 0 and "no *.3dtrajetories.csv" in r.stderr, f"no tracks: {r.returncode} {r.stderr}")
    print("ok")


if __name__ == "__main__":
    main()
