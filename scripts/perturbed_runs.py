#!/usr/bin/env python3
"""How much of a tracking result is chance: the trial tracked and scored again with a fraction
of its detections dropped at random, once per seed.

On a crowd (CMC2) one identity switch cascades, and a single run moves by +-0.08 IDF1 with any
small change; docs/results.md's "mean of 16 runs with 5 % of the boxes dropped" figures come from
this script. It copies TRIAL (a folder `mvtrack track` reads) once per run into a scratch
folder, drops each detection with probability --drop (seed --seed + run), runs
`mvtrack track COPY` and `mvtrack evaluate COPY --json ...` with the given config and
evaluate arguments (`{dir}` in them stands for the copy), and prints each run's MOTA / IDF1 and
their mean, min and max. Run 0 (--with-original) is the trial as it is. With --every K the
copies keep only every K-th frame (from --phase), renumbered, at 1/K of the frame rate: the
detections, every CSV with a `frame` column (the truth) and the rig config's fps (the trial's
rig.yaml, else --config or the built-in config as `mvtrack config show` prints it), so a rig is
tried at a lower frame rate with the same detector.

  scripts/perturbed_runs.py build/tests/real_data/cmc2 --runs 16 -- --class person --threshold 0.5
  scripts/perturbed_runs.py build/tests/independent_sim/s951t01 --runs 3 -- --truth {dir}/gt.csv
  scripts/perturbed_runs.py build/tests/real_data/cmc2 --every 2 --phase 1 --drop 0 --runs 1 -- --class person --threshold 0.5

Needs python3-yaml (scripts/setup.sh installs it)."""

import argparse
import csv
import json
import pathlib
import random
import shutil
import statistics
import subprocess
import sys
import tempfile

import yaml

ROOT = pathlib.Path(__file__).resolve().parent.parent
LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
# What `mvtrack track` and `evaluate` write: not copied, so every run starts from the input.
OUTPUTS = ("*.3dtrajetories.*", "evaluation.json", "ev.json", "eval.json")


def drop_detections(trial, fraction, seed):
    """Drops each detection of every *.yolodetections.yaml in `trial` with probability
    `fraction`; returns (kept, total)."""
    rng = random.Random(seed)
    kept = total = 0
    for path in sorted(trial.glob("*.yolodetections.yaml")):
        with open(path) as f:
            frames = yaml.load(f, Loader=LOADER) or {}
        for key, boxes in frames.items():
            if not boxes:
                continue
            total += len(boxes)
            frames[key] = [b for b in boxes if rng.random() >= fraction]
            kept += len(frames[key])
        tmp = path.with_suffix(".tmp")
        with open(tmp, "w") as f:
            yaml.dump(frames, f, Dumper=DUMPER, default_flow_style=None)
        tmp.replace(path)
    return kept, total


def keep_every(mvtrack, trial, config, every, phase):
    """Keeps frames f with f % every == phase in `trial`, renumbered (f - phase) // every, and
    divides the frame rate by `every`; returns the config to use (the copy's rig.yaml)."""
    keep = lambda frame: frame % every == phase
    for path in sorted(trial.glob("*.yolodetections.yaml")):
        with open(path) as f:
            frames = yaml.load(f, Loader=LOADER) or {}
        frames = {str((int(k) - phase) // every): v for k, v in frames.items() if keep(int(k))}
        with open(path, "w") as f:
            yaml.dump(frames, f, Dumper=DUMPER, default_flow_style=None)
    for path in sorted(trial.glob("*.csv")):
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
        if not rows or "frame" not in rows[0]:
            continue
        column = rows[0].index("frame")
        kept = [rows[0]] + [r[:column] + [str((int(r[column]) - phase) // every)] + r[column + 1:]
                            for r in rows[1:] if r and keep(int(r[column]))]
        with open(path, "w", newline="") as f:
            csv.writer(f, lineterminator="\n").writerows(kept)
    return edit_rig(mvtrack, trial, config, lambda text: text.update(fps=float(text["fps"]) / every))


def edit_rig(mvtrack, trial, config, change):
    """Applies `change` (a function of the loaded YAML mapping) to `trial`'s rig.yaml, which is
    first `config` as `mvtrack config show` prints it (the built-in config when None) unless
    `config` is that file already; returns its path."""
    rig = trial / "rig.yaml"
    if config != str(rig):
        shown = subprocess.run([mvtrack, "--quiet", "config", "show"] + (["--config", config] if config else []),
                               check=True, capture_output=True, text=True).stdout
        rig.write_text(shown)
    with open(rig) as f:
        text = yaml.load(f, Loader=LOADER)
    change(text)
    with open(rig, "w") as f:
        yaml.dump(text, f, Dumper=DUMPER, default_flow_style=None, sort_keys=False)
    return str(rig)


def score(mvtrack, trial, config, evaluate_args):
    """Tracks and evaluates `trial`; returns the evaluation's overall figures."""
    config_args = ["--config", config] if config else []
    subprocess.run([mvtrack, "--quiet", "track", str(trial)] + config_args, check=True, stdout=subprocess.DEVNULL)
    report = trial / "perturbed_runs.evaluation.json"
    args = [a.replace("{dir}", str(trial)) for a in evaluate_args]
    subprocess.run([mvtrack, "--quiet", "evaluate", str(trial)] + config_args + ["--json", str(report)] + args, check=True,
                   stdout=subprocess.DEVNULL)
    with open(report) as f:
        return json.load(f)["overall"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     epilog="Arguments after -- go to mvtrack evaluate ({dir}: the run's copy).")
    parser.add_argument("trial", type=pathlib.Path, help="trial folder (left untouched)")
    parser.add_argument("--runs", type=int, default=16, help="perturbed runs (default 16)")
    parser.add_argument("--drop", type=float, default=0.05, help="share of detections dropped per run (default 0.05)")
    parser.add_argument("--seed", type=int, default=1, help="seed of run 1; run k uses seed + k - 1")
    parser.add_argument("--config", help="rig config for track and evaluate (default: the trial's own rig.yaml, "
                        "else the built-in TSD config); a relative path is taken in the trial folder's copy")
    parser.add_argument("--with-original", action="store_true", help="also score the trial as it is (run 0)")
    parser.add_argument("--every", type=int, default=1, help="keep every K-th frame, at 1/K of the frame rate (default 1)")
    parser.add_argument("--phase", type=int, default=0, help="with --every: the first frame kept (default 0)")
    parser.add_argument("--mvtrack", default=str(ROOT / "build" / "src" / "mvtrack" / "cli" / "mvtrack"))
    parser.add_argument("--json", type=pathlib.Path, help="write the runs and their summary here")
    argv = sys.argv[1:]
    split = argv.index("--") if "--" in argv else len(argv)
    a = parser.parse_args(argv[:split])
    a.evaluate_args = argv[split + 1:]  # after --: arguments for mvtrack evaluate
    if a.runs < 1 or not 0.0 <= a.drop < 1.0:
        sys.exit("perturbed_runs: --runs must be >= 1 and --drop in [0, 1)")
    if a.every < 1 or not 0 <= a.phase < a.every:
        sys.exit("perturbed_runs: --every must be >= 1 and --phase in [0, every)")
    if not a.trial.is_dir():
        sys.exit(f"perturbed_runs: {a.trial}: not a folder")
    runs = []
    with tempfile.TemporaryDirectory(prefix="mvtrack_perturbed_") as scratch:
        for k in range(0 if a.with_original else 1, a.runs + 1):
            copy = pathlib.Path(scratch) / f"run{k}"
            shutil.copytree(a.trial, copy, ignore=shutil.ignore_patterns(*OUTPUTS))
            config = a.config
            if config and not pathlib.Path(config).is_absolute():
                config = str(copy / config)
            elif not config and (copy / "rig.yaml").exists():
                config = str(copy / "rig.yaml")
            try:
                if a.every > 1:
                    config = keep_every(a.mvtrack, copy, config, a.every, a.phase)
                kept, total = drop_detections(copy, a.drop, a.seed + k - 1) if k > 0 else (None, None)
                overall = score(a.mvtrack, copy, config, a.evaluate_args)
            except subprocess.CalledProcessError as e:
                sys.exit(f"perturbed_runs: run {k}: `{' '.join(e.cmd)}` failed (exit {e.returncode}; its message above)")
            run = {"run": k, "seed": a.seed + k - 1 if k > 0 else None, "detections_kept": kept,
                   "detections": total, "mota": overall["mota"], "idf1": overall["idf1"]}
            runs.append(run)
            print(f"run {k:2d}: MOTA {run['mota']:.3f}  IDF1 {run['idf1']:.3f}" +
                  (f"  ({kept} of {total} detections)" if k > 0 else "  (as it is)"), flush=True)
            shutil.rmtree(copy)
    perturbed = [r for r in runs if r["run"] > 0]
    summary = {}
    for key in ("mota", "idf1"):
        values = [r[key] for r in perturbed]
        summary[key] = {"mean": statistics.fmean(values), "min": min(values), "max": max(values)}
    print(f"{len(perturbed)} runs with {a.drop:.0%} of the detections dropped: "
          f"MOTA mean {summary['mota']['mean']:.3f} ({summary['mota']['min']:.3f}-{summary['mota']['max']:.3f}), "
          f"IDF1 mean {summary['idf1']['mean']:.3f} ({summary['idf1']['min']:.3f}-{summary['idf1']['max']:.3f})")
    if a.json:
        tmp = a.json.with_suffix(".tmp")
        tmp.write_text(json.dumps({"runs": runs, "summary": summary}, indent=2))
        tmp.replace(a.json)


if __name__ == "__main__":
    main()
