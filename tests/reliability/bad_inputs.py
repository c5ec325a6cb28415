#!/usr/bin/env python3
"""Runs mvtrack on every file of the bad-input corpus (tests/data/bad/) and checks that each
fails the way tests/data/bad/cases.tsv says: the exit code, a message naming the file and
matching the expected pattern, never a crash or an "internal error", and nothing written
before lost (earlier trajectories, plots and poses byte-identical; no half output).

The folder a file sits in says which role it plays (how mvtrack meets it):
  detections/    a camera's *.yolodetections.yaml          -> mvtrack track TRIAL
  poses/         the trial's *.cameraposes.yaml            -> mvtrack track TRIAL
  annotations/   the trial's *.imageannotations.yaml       -> mvtrack calibrate TRIAL
  rig/           a rig config                              -> mvtrack config check -c FILE
  groundtruth/   a ground-truth CSV                        -> mvtrack evaluate TRIAL --truth FILE
  trajectories/  trajectories YAML or CSV                  -> mvtrack evaluate TRIAL --tracks FILE
  mot/           MOTChallenge detections                   -> mvtrack convert detections FILE OUT --from mot
  calibration/   P-matrix / OpenCV / TOML calibrations     -> mvtrack convert calibration FILE OUT.yaml --to config
  onnx/          a YOLO model                              -> mvtrack detect VIDEO_TRIAL --model FILE
  ultralytics/   one label file of a --save-txt folder     -> mvtrack convert detections DIR OUT --from ultralytics

Usage: bad_inputs.py MVTRACK CORPUS_DIR WORK_DIR [--list]  (--list: print what each case gives)
"""
import csv
import hashlib
import os
import re
import shutil
import subprocess
import sys

PREFIX = "s910t01.mocap.objecttracking"
TIMEOUT_S = 120


def run(cmd, cwd=None):
    try:
        p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, errors="replace", timeout=TIMEOUT_S)
        return p.returncode, p.stdout + p.stderr
    except subprocess.TimeoutExpired:
        return "timeout", ""


def digest(folder):
    out = {}
    for name in sorted(os.listdir(folder)):
        path = os.path.join(folder, name)
        if os.path.isfile(path):
            with open(path, "rb") as f:
                out[name] = hashlib.sha256(f.read()).hexdigest()
    return out


def make_fixtures(mvtrack, work):
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    trial = os.path.join(work, "fixture", "s910t01")
    rc, out = run([mvtrack, "--quiet", "simulate", trial, "--duration", "4", "--objects", "4", "--seed", "5",
                   "--session", "910", "--trial", "1"])
    if rc != 0:
        sys.exit(f"simulate failed: {out}")
    shutil.copy(os.path.join(trial, PREFIX + ".cameraposes.groundtruth.yaml"),
                os.path.join(trial, PREFIX + ".cameraposes.yaml"))
    rc, out = run([mvtrack, "--quiet", "track", trial])
    if rc != 0:
        sys.exit(f"track failed on the fixture: {out}")
    video = os.path.join(work, "fixture", "s911t01")
    rc, out = run([mvtrack, "--quiet", "simulate", video, "--duration", "0.5", "--objects", "2", "--seed", "6",
                   "--session", "911", "--trial", "1", "--render-videos"])
    if rc != 0:
        sys.exit(f"simulate --render-videos failed: {out}")
    for name in os.listdir(video):  # detect must write these; a failed run none
        if name.endswith(".yolodetections.yaml"):
            os.remove(os.path.join(video, name))
    return trial, video


def prepare(mvtrack, role, src, case_dir, trial, video):
    """Copies what the case needs into case_dir; returns (command, placed file, outputs not to appear)."""
    t = os.path.join(case_dir, "s910t01")
    name = os.path.basename(src)
    if role in ("detections", "poses", "annotations", "groundtruth", "trajectories"):
        shutil.copytree(trial, t)
    if role == "detections":
        placed = os.path.join(t, PREFIX + ".ceiling.yolodetections.yaml")
        shutil.copy(src, placed)
        return [mvtrack, "track", t], placed, []
    if role == "poses":
        placed = os.path.join(t, PREFIX + ".cameraposes.yaml")
        shutil.copy(src, placed)
        return [mvtrack, "track", t], placed, []
    if role == "annotations":
        placed = os.path.join(t, PREFIX + ".imageannotations.yaml")
        shutil.copy(src, placed)
        return [mvtrack, "calibrate", t], placed, []
    if role == "rig":
        placed = os.path.join(case_dir, name)
        shutil.copy(src, placed)
        return [mvtrack, "config", "check", "-c", placed], placed, []
    if role in ("groundtruth", "trajectories"):
        placed = os.path.join(case_dir, name)
        shutil.copy(src, placed)
        flag = "--truth" if role == "groundtruth" else "--tracks"
        return [mvtrack, "evaluate", t, flag, placed], placed, []
    if role == "mot":
        placed = os.path.join(case_dir, name)
        shutil.copy(src, placed)
        out = os.path.join(case_dir, "out.yolodetections.yaml")
        return [mvtrack, "convert", "detections", placed, out, "--from", "mot", "--class", "plate"], placed, [out]
    if role == "calibration":
        placed = os.path.join(case_dir, name)
        shutil.copy(src, placed)
        out = os.path.join(case_dir, "out.rig.yaml")
        cmd = [mvtrack, "convert", "calibration", placed, out, "--to", "config"]
        if name.startswith("pmatrix"):
            cmd += ["--from", "pmatrix", "--names", "table-side"]
        return cmd, placed, [out]
    if role == "onnx":
        v = os.path.join(case_dir, "s911t01")
        shutil.copytree(video, v)
        placed = os.path.join(case_dir, name)
        shutil.copy(src, placed)
        return [mvtrack, "detect", v, "--model", placed, "--camera", "ceiling"], placed, \
            [os.path.join(v, "s911t01.mocap.objecttracking.ceiling.yolodetections.yaml")]
    if role == "ultralytics":
        labels = os.path.join(case_dir, "labels")
        os.makedirs(labels)
        placed = os.path.join(labels, "video_1.txt")
        shutil.copy(src, placed)
        names = os.path.join(case_dir, "names.txt")
        with open(names, "w") as f:
            f.write("plate\nbutter\n")
        out = os.path.join(case_dir, "out.yolodetections.yaml")
        return [mvtrack, "convert", "detections", labels, out, "--from", "ultralytics",
                "--image-size", "1280x720", "--names", names], placed, [out]
    raise SystemExit(f"unknown role folder '{role}'")


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    mvtrack, corpus, work = sys.argv[1:4]
    listing = "--list" in sys.argv
    mvtrack = os.path.abspath(mvtrack)
    trial, video = make_fixtures(mvtrack, os.path.abspath(work))
    with open(os.path.join(corpus, "cases.tsv"), newline="") as f:
        cases = [row for row in csv.DictReader(f, delimiter="\t")]
    listed = {row["file"] for row in cases}
    on_disk = {os.path.relpath(os.path.join(d, n), corpus) for d, _, ns in os.walk(corpus) for n in ns
               if n != "cases.tsv"}
    failures = []
    if on_disk - listed and not listing:
        failures.append(f"files without a row in cases.tsv: {sorted(on_disk - listed)}")
    rows = cases if not listing else [{"file": p, "exit": "", "message": ""} for p in sorted(on_disk)]
    passed = 0
    for i, row in enumerate(rows):
        rel = row["file"]
        role = rel.split("/")[0]
        case_dir = os.path.join(work, "cases", f"{i:03d}")
        os.makedirs(case_dir)
        cmd, placed, not_written = prepare(mvtrack, role, os.path.join(corpus, rel), case_dir, trial, video)
        folder = os.path.dirname(placed) if role in ("detections", "poses", "annotations") else None
        before = digest(folder) if folder else {}
        rc, out = run(cmd)
        first = out.strip().splitlines()[-1] if out.strip() else ""
        if listing:
            print(f"{rel}\t{rc}\t{first}")
            continue
        problems = []
        if rc == "timeout":
            problems.append(f"no answer within {TIMEOUT_S} s")
        elif rc < 0 or rc > 2:
            problems.append(f"crashed (exit {rc})")
        elif str(rc) != row["exit"]:
            problems.append(f"exit {rc}, expected {row['exit']}")
        if "internal error" in out:
            problems.append("says 'internal error'")
        if row["exit"] != "0" and os.path.basename(placed) not in out and os.path.dirname(placed) not in out:
            problems.append(f"message does not name {os.path.basename(placed)}")
        if not re.search(row["message"], out):
            problems.append(f"message does not match /{row['message']}/")
        if folder:
            after = digest(folder)
            lost = [n for n, h in before.items() if n != os.path.basename(placed) and after.get(n) != h]
            if lost and row["exit"] != "0":
                problems.append(f"earlier outputs changed or lost: {lost}")
        for path in not_written:
            if row["exit"] != "0" and os.path.exists(path):
                problems.append(f"wrote {os.path.basename(path)} although it failed")
        if problems:
            failures.append(f"{rel}: " + "; ".join(problems) + f"\n    output: {out.strip()[-600:]}")
        else:
            passed += 1
            shutil.rmtree(case_dir)
    if listing:
        return 0
    for f in failures:
        print("FAIL", f)
    print(f"bad inputs: {passed} passed, {len(rows) - passed} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
