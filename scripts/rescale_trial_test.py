#!/usr/bin/env python3
"""scripts/rescale_trial.py on a tiny trial in both detection layouts (the TSD's published one, a
number a line, and mvtrack's compact one, a detection a line) and a config: every box number and
every camera's pixel intrinsics scaled, nothing else changed; a detection that is not a box is
refused."""

import pathlib
import subprocess
import sys
import tempfile

import yaml

SCRIPT = pathlib.Path(__file__).with_name("rescale_trial.py")

PUBLISHED = """'0':
- - utensil, pasta
  - - 262.84
    - 293.97
    - 81.51
    - 30.80
  - 0.9546
'1': []
"""
COMPACT = """'0':
- [person, [1152.5, 846.25, 409.0, 347.5], 0.997]
- ['utensil, pasta', [10.0, 20.0, 30.0, 40.0], 0.5]
"""
CONFIG = """cameras:
  - name: a
    intrinsics: {fx: 750.0, fy: 750.0, cx: 640.0, cy: 360.0, k1: 0.09, width_px: 1280, height_px: 720}
plotting:
  width_px: 1600
"""


def run(*args):
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], capture_output=True, text=True)


def main():
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        trial = tmp / "trial"
        trial.mkdir()
        (trial / "t.a.yolodetections.yaml").write_text(PUBLISHED)
        (trial / "t.b.yolodetections.yaml").write_text(COMPACT)
        (trial / "gt.csv").write_text("frame,object_id\n")
        (tmp / "rig.yaml").write_text(CONFIG)
        r = run(trial, tmp / "out", 2, "--config", tmp / "rig.yaml")
        assert r.returncode == 0, r.stderr
        assert "3 boxes of 2 cameras and 1 cameras' intrinsics x 2" in r.stdout, r.stdout
        a = yaml.safe_load((tmp / "out" / "t.a.yolodetections.yaml").read_text())
        assert a == {"0": [["utensil, pasta", [525.68, 587.94, 163.02, 61.6], 0.9546]], "1": []}, a
        b = yaml.safe_load((tmp / "out" / "t.b.yolodetections.yaml").read_text())
        assert b == {"0": [["person", [2305.0, 1692.5, 818.0, 695.0], 0.997],
                           ["utensil, pasta", [20.0, 40.0, 60.0, 80.0], 0.5]]}, b
        config = yaml.safe_load((tmp / "out" / "rig.yaml").read_text())
        assert config["cameras"][0]["intrinsics"] == {"fx": 1500.0, "fy": 1500.0, "cx": 1280.0, "cy": 720.0, "k1": 0.09,
                                                      "width_px": 2560, "height_px": 1440}, config
        assert config["plotting"] == {"width_px": 1600}, config  # not an intrinsic
        assert (tmp / "out" / "gt.csv").exists()
        # A detection that is not a box: refused, saying which file.
        (trial / "t.a.yolodetections.yaml").write_text(PUBLISHED.replace("    - 30.80\n", ""))
        r = run(trial, tmp / "bad", 2, "--config", tmp / "rig.yaml")
        assert r.returncode != 0 and "t.a.yolodetections.yaml" in r.stderr and "not [class" in r.stderr, r.stderr
        r = run(trial, tmp / "bad", 0, "--config", tmp / "rig.yaml")
        assert r.returncode != 0 and "factor" in r.stderr, r.stderr
    print("rescale_trial: ok")


if __name__ == "__main__":
    main()
