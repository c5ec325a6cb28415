#!/usr/bin/env python3
"""perturbed_runs.py drops what it says and scores what mvtrack scores: on a 10 s simulated
trial (calibrated), run 0 is the trial as it is, each perturbed run keeps about 1 - drop of the
detections, the same seed keeps the same ones, --every K keeps a K-th of the frames (truth and
frame rate alike), the trial folder is left untouched, and a failing
mvtrack call ends the script with a message instead of a traceback.
Usage: perturbed_runs_test.py MVTRACK"""

import json
import pathlib
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent
SCRIPT = ROOT / "scripts" / "perturbed_runs.py"


def expect(condition, message):
    if not condition:
        print("FAILED:", message)
        sys.exit(1)


def runs(mvtrack, trial, out, *extra):
    r = subprocess.run([sys.executable, str(SCRIPT), str(trial), "--mvtrack", mvtrack, "--json", str(out)] + list(extra),
                       capture_output=True, text=True)
    return r, (json.loads(out.read_text()) if r.returncode == 0 else None)


def main():
    mvtrack = sys.argv[1]
    with tempfile.TemporaryDirectory() as tmp:
        trial = pathlib.Path(tmp) / "trial"
        subprocess.run([mvtrack, "--quiet", "simulate", str(trial), "--duration", "10", "--seed", "3"], check=True,
                       stdout=subprocess.DEVNULL)
        subprocess.run([mvtrack, "--quiet", "calibrate", str(trial)], check=True, stdout=subprocess.DEVNULL)
        before = sorted(p.name for p in trial.iterdir())
        r, a = runs(mvtrack, trial, pathlib.Path(tmp) / "a.json", "--runs", "2", "--drop", "0.3", "--with-original")
        expect(r.returncode == 0, f"the script failed: {r.stderr}")
        expect([x["run"] for x in a["runs"]] == [0, 1, 2], f"runs 0, 1, 2 expected: {a['runs']}")
        original = a["runs"][0]
        expect(original["detections_kept"] is None and original["mota"] > 0.95, f"run 0 is the trial as it is: {original}")
        for x in a["runs"][1:]:
            share = x["detections_kept"] / x["detections"]
            expect(0.65 < share < 0.75, f"about 70 % kept with --drop 0.3, got {share:.3f}")
            expect(x["mota"] <= 1.0 and x["idf1"] <= 1.0, f"figures are scores: {x}")
        expect(a["runs"][1]["detections_kept"] != a["runs"][2]["detections_kept"], "two seeds drop different boxes")
        expect(abs(a["summary"]["mota"]["mean"] - (a["runs"][1]["mota"] + a["runs"][2]["mota"]) / 2) < 1e-12,
               "the mean is over the perturbed runs only")
        r, b = runs(mvtrack, trial, pathlib.Path(tmp) / "b.json", "--runs", "1", "--drop", "0.3")
        expect(r.returncode == 0 and b["runs"][0] == a["runs"][1], "the same seed gives the same run")
        expect(sorted(p.name for p in trial.iterdir()) == before, "the trial folder is left as it was")
        # Every third frame at 10 fps: a third of the detections, the truth thinned alike (else
        # two thirds of it would be missed), the built-in config's fps divided.
        r, c = runs(mvtrack, trial, pathlib.Path(tmp) / "e.json", "--runs", "1", "--drop", "0", "--every", "3",
                    "--phase", "1")
        expect(r.returncode == 0, f"--every 3 failed: {r.stderr[-300:]}")
        share = c["runs"][0]["detections"] / a["runs"][1]["detections"]
        expect(0.30 < share < 0.37, f"a third of the detections with --every 3, got {share:.3f}")
        expect(c["runs"][0]["mota"] > 0.8, f"thinned truth and 10 fps track alike: {c['runs'][0]}")
        expect(sorted(p.name for p in trial.iterdir()) == before, "the trial folder is left as it was")
        r, _ = runs(mvtrack, trial, pathlib.Path(tmp) / "f.json", "--every", "2", "--phase", "2")
        expect(r.returncode != 0 and "--phase" in r.stderr, f"a phase beyond --every is refused: {r.stderr[-300:]}")
        r, _ = runs(mvtrack, trial, pathlib.Path(tmp) / "c.json", "--runs", "1", "--", "--threshold", "-1")
        expect(r.returncode != 0 and "failed" in r.stderr and "Traceback" not in r.stderr,
               f"a failing evaluate ends the script with a message: {r.stderr[-300:]}")
    print("perturbed_runs: ok")


if __name__ == "__main__":
    main()
