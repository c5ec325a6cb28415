#!/usr/bin/env python3
"""The generalisation protocol (issue 28): every dataset we have, each as it is, at half its
frame rate and with 5 % of its boxes dropped over several seeds, in one table of MOTA, IDF1 and
HOTA (mean and min-max over the runs per dataset).

A change to the tracker is kept when it raises the mean and lowers no dataset below its previous
min (docs/results.md, "The generalisation protocol"): a figure reached on one run of one
sequence says little (CMC2's IDF1 swung 0.62-0.995 over perturbed runs), and options searched on
one sequence did not carry over to an unseen one.

Datasets (from the shared data beside the clone, ../shared/data, READMEs there), prepared once
into --work as the ctests prepare them (unpack, `mvtrack convert`), then tracked and scored by
scripts/perturbed_runs.py's functions with the settings of their ctests:
  s951t01, s952t01         independent simulator, TSD-like, built-in config, 0.15 m
  s951t01_two_cameras      s951t01 seen by its table-side and front cameras only
  s952t01_two_cameras      s952t01 likewise
  cmc1, cmc2               CMC, people preset, 3D centroid at 0.5 m
  wildtrack                WILDTRACK's shared first 200 annotated frames, ground plane at 1 m

  scripts/generalisation.py                       # every dataset, 4 seeds (about 10 min here)
  scripts/generalisation.py --datasets cmc2 --seeds 8 --json out.json
  scripts/generalisation.py --datasets cmc1 cmc2 wildtrack --set tracking.association.gate_chi2=25
With --set KEY=VALUE (repeatable) every run's config has that option changed (the dataset's
rig.yaml, or the built-in config as `mvtrack config show` prints it): one change tried on every
dataset and perturbation at once; VALUE is read as YAML.
Exit 0 with "SKIPPED: ..." when the shared data is absent (the ctest's skip)."""

import argparse
import json
import pathlib
import shutil
import statistics
import subprocess
import sys
import tarfile
import tempfile

import yaml

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))
import perturbed_runs  # noqa: E402  (its drop / frame-rate / scoring functions)

DATASETS = ("s951t01", "s952t01", "s951t01_two_cameras", "s952t01_two_cameras", "cmc1", "cmc2", "wildtrack")
METRICS = ("mota", "idf1", "hota")


def run(*cmd):
    subprocess.run([str(c) for c in cmd], check=True, stdout=subprocess.DEVNULL)


def unpack(tarball, into):
    with tarfile.open(tarball) as t:
        t.extractall(into)


def prepare(mvtrack, shared, work, name):
    """The dataset's trial folder (prepared once) and its evaluate arguments; None when its data
    is absent."""
    trial = work / name
    sim = name.split("_")[0]
    if name.startswith("s95"):
        pack = shared / "independent-sim" / f"{sim}.tar.xz"
        evaluate = ["--truth", "{dir}/gt.csv"]
    elif name.startswith("cmc"):
        pack = shared / "real" / "cmc" / f"CMC{name[3]}.tar.xz"
        evaluate = ["--class", "person", "--threshold", "0.5"]
    else:
        pack = shared / "real" / "wildtrack" / "wildtrack-first200.tar.xz"
        evaluate = ["--class", "person", "--ground-plane", "--threshold", "1"]
    if not pack.exists():
        return None
    if (trial / ".prepared").exists():
        return trial, evaluate
    shutil.rmtree(trial, ignore_errors=True)
    unpacked = work / f"{name}.unpacked"
    shutil.rmtree(unpacked, ignore_errors=True)
    unpack(pack, unpacked)
    if name.startswith("s95"):
        (unpacked / sim).rename(trial)
        if name.endswith("two_cameras"):
            for f in trial.glob("*.yolodetections.yaml"):
                if f.name.split(".")[-3] not in ("table-side", "front"):
                    f.unlink()
    elif name.startswith("cmc"):
        devkit = unpacked / "release" / "amilan-motchallenge-devkit-CLEARMOT"
        gt = "J_1_1" if name == "cmc1" else "J_5_2"
        run(mvtrack, "--quiet", "convert", "cmc", "--detections",
            unpacked / "Detections/results/faster_rcnn_resnet50_coco_2018_01_28" / f"CMC{name[3]}",
            "--cameras", shared / "real/cmc/camera_matrices_P_3x4.txt",
            "--truth", devkit / f"GT_{gt}_WORLD_CENTROID.txt", trial)
    else:
        run(mvtrack, "--quiet", "convert", "wildtrack", "--annotations", unpacked / "annotations_positions",
            "--calibrations", unpacked / "calibrations", trial)
    shutil.rmtree(unpacked, ignore_errors=True)
    (trial / ".prepared").touch()
    return trial, evaluate


def set_options(mvtrack, copy, config, settings):
    """Writes the copy's rig.yaml with `settings` ((dotted key, YAML value) pairs) applied; returns it."""
    def change(text):
        for key, value in settings:
            *path, last = key.split(".")
            node = text
            for part in path:  # a file on a preset holds only the sections it changes
                node = node.setdefault(part, {})
                if not isinstance(node, dict):
                    sys.exit(f"generalisation: --set {key}: {part} is not a section of the rig config")
            node[last] = yaml.load(value, Loader=perturbed_runs.LOADER)  # mvtrack refuses an unknown key
    return perturbed_runs.edit_rig(mvtrack, copy, config, change)


def score_variant(mvtrack, trial, evaluate, scratch, label, every=1, drop=0.0, seed=0, settings=()):
    copy = scratch / label
    shutil.rmtree(copy, ignore_errors=True)
    shutil.copytree(trial, copy, ignore=shutil.ignore_patterns(*perturbed_runs.OUTPUTS))
    config = str(copy / "rig.yaml") if (copy / "rig.yaml").exists() else None
    if settings:
        config = set_options(mvtrack, copy, config, settings)
    if every > 1:
        config = perturbed_runs.keep_every(mvtrack, copy, config, every, 0)
    if drop > 0:
        perturbed_runs.drop_detections(copy, drop, seed)
    overall = perturbed_runs.score(mvtrack, copy, config, evaluate)
    shutil.rmtree(copy)
    return {"variant": label, **{m: overall[m] for m in METRICS}}


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--datasets", nargs="+", choices=DATASETS, default=list(DATASETS))
    p.add_argument("--seeds", type=int, default=4, help="runs with 5 %% of the boxes dropped (default 4)")
    p.add_argument("--first-seed", type=int, default=101,
                   help="seed of the first dropped-box run (default 101: the people options were compared on "
                        "scripts/perturbed_runs.py's seeds 1-32, and runs on those seeds favour the values chosen "
                        "on them)")
    p.add_argument("--no-half-rate", action="store_true", help="skip the half frame rate run")
    p.add_argument("--shared", type=pathlib.Path, default=ROOT.parent / "shared" / "data")
    p.add_argument("--work", type=pathlib.Path, default=ROOT / "build" / "generalisation")
    p.add_argument("--mvtrack", default=str(ROOT / "build" / "src" / "mvtrack" / "cli" / "mvtrack"))
    p.add_argument("--json", type=pathlib.Path, help="write every run and the summary here")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="change this option in every run's config (repeatable), e.g. tracking.association.gate_chi2=25")
    p.add_argument("--min-mean", type=float, help="exit 1 when the mean MOTA or IDF1 over the datasets is below this")
    a = p.parse_args()
    if a.seeds < 0:
        sys.exit("generalisation: --seeds must be >= 0")
    settings = []
    for item in a.set:
        key, eq, value = item.partition("=")
        if not eq or not key:
            sys.exit(f"generalisation: --set {item}: expected KEY=VALUE, e.g. tracking.association.gate_chi2=25")
        settings.append((key, value))
    a.work.mkdir(parents=True, exist_ok=True)
    results = {}
    with tempfile.TemporaryDirectory(prefix="mvtrack_generalisation_") as tmp:
        scratch = pathlib.Path(tmp)
        for name in a.datasets:
            prepared = prepare(a.mvtrack, a.shared, a.work, name)
            if prepared is None:
                print(f"{name}: no data under {a.shared}, left out", flush=True)
                continue
            trial, evaluate = prepared
            try:
                runs = [score_variant(a.mvtrack, trial, evaluate, scratch, "as is", settings=settings)]
                if not a.no_half_rate:
                    runs.append(score_variant(a.mvtrack, trial, evaluate, scratch, "half rate", every=2,
                                              settings=settings))
                for s in range(a.first_seed, a.first_seed + a.seeds):
                    runs.append(score_variant(a.mvtrack, trial, evaluate, scratch, f"drop 5% seed {s}", drop=0.05,
                                              seed=s, settings=settings))
            except subprocess.CalledProcessError as e:
                sys.exit(f"generalisation: {name}: `{' '.join(map(str, e.cmd))}` failed (exit {e.returncode})")
            results[name] = runs
            for r in runs:
                print(f"{name} {r['variant']}: " + ", ".join(f"{m.upper()} {r[m]:.3f}" for m in METRICS), flush=True)
    if not results:
        print(f"SKIPPED: none of the datasets is under {a.shared}")
        return
    summary = {}
    print("\n| dataset | runs | as is MOTA / IDF1 / HOTA | MOTA mean (min-max) | IDF1 mean (min-max) | "
          "HOTA mean (min-max) |\n|---|---|---|---|---|---|")
    for name, runs in results.items():
        summary[name] = {m: {"mean": statistics.fmean(r[m] for r in runs), "min": min(r[m] for r in runs),
                             "max": max(r[m] for r in runs)} for m in METRICS}
        s = summary[name]
        first = runs[0]
        print(f"| {name} | {len(runs)} | {first['mota']:.3f} / {first['idf1']:.3f} / {first['hota']:.3f} | " +
              " | ".join(f"{s[m]['mean']:.3f} ({s[m]['min']:.3f}-{s[m]['max']:.3f})" for m in METRICS) + " |")
    means = {m: statistics.fmean(summary[n][m]["mean"] for n in summary) for m in METRICS}
    print(f"\nmean over the {len(summary)} datasets: " + ", ".join(f"{m.upper()} {means[m]:.3f}" for m in METRICS))
    if a.json:
        tmp = a.json.with_suffix(".tmp")
        tmp.write_text(json.dumps({"runs": results, "summary": summary, "mean": means}, indent=2))
        tmp.replace(a.json)
    if a.min_mean is not None and min(means["mota"], means["idf1"]) < a.min_mean:
        sys.exit(f"generalisation: mean MOTA {means['mota']:.3f} / IDF1 {means['idf1']:.3f} below {a.min_mean}")


if __name__ == "__main__":
    main()
