#!/usr/bin/env python3
"""Fault injection against the mvtrack CLI (issue 16):

1. kill -9 at random moments of `track`, `run` and `batch` (KILLS times each, seeded): a rerun
   must finish with outputs byte-identical to an uninterrupted run, and no temporary file may
   be left behind. Files that differ between two uninterrupted runs (stage timings) are
   compared by name only, and listed.
2. A full disk (RLIMIT_FSIZE: writes past the limit fail with EFBIG, as on a full file system):
   `track` fails with exit 1 and a message naming the file it could not write, and every output
   of an earlier run is still intact.

Usage: faults.py MVTRACK WORK_DIR [KILLS]
Prints one line per check and a closing 'N passed, N failed'.
"""
import hashlib
import re
import os
import random
import resource
import shutil
import signal
import subprocess
import sys
import time

RNG = random.Random(16)
VOLATILE = r"(^|/)\.mvtrack/|mvtrack_batch_summary\."


def sh(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, errors="replace", timeout=600, **kw)


def tree_digest(root):
    out = {}
    for d, _, names in os.walk(root):
        for n in names:
            p = os.path.join(d, n)
            with open(p, "rb") as f:
                out[os.path.relpath(p, root)] = hashlib.sha256(f.read()).hexdigest()
    return out


def simulate(mvtrack, folder, session, seed, seconds):
    r = sh([mvtrack, "--quiet", "simulate", folder, "--duration", str(seconds), "--objects", "8", "--seed", str(seed),
            "--session", str(session), "--trial", "1"])
    if r.returncode != 0:
        sys.exit(f"simulate failed: {r.stdout}{r.stderr}")


def fresh_copy(src, dst):
    shutil.rmtree(dst, ignore_errors=True)
    shutil.copytree(src, dst)


def timed_run(cmd):
    t0 = time.monotonic()
    r = sh(cmd)
    return r, time.monotonic() - t0


class Checks:
    def __init__(self):
        self.passed = 0
        self.failed = []

    def check(self, ok, what):
        print(("ok   " if ok else "FAIL ") + what, flush=True)
        if ok:
            self.passed += 1
        else:
            self.failed.append(what)


def kill_scenario(checks, name, pristine, work, make_cmd, kills):
    """Reference runs, then `kills` runs killed at random moments, each followed by a rerun."""
    ref_a, ref_b = os.path.join(work, name + "-ref-a"), os.path.join(work, name + "-ref-b")
    fresh_copy(pristine, ref_a)
    r, seconds = timed_run(make_cmd(ref_a))
    checks.check(r.returncode == 0, f"{name}: uninterrupted run exits 0 ({seconds:.2f} s)")
    fresh_copy(pristine, ref_b)
    sh(make_cmd(ref_b))
    a, b = tree_digest(ref_a), tree_digest(ref_b)
    # Stage timings (summaries, stamps, logs, the batch table) differ from run to run, even when
    # two clean runs happen to agree to the millisecond.
    volatile = sorted(k for k in a if b.get(k) != a[k] or re.search(VOLATILE, k))
    if volatile:
        print(f"     {name}: compared by name only (they differ between two clean runs): {', '.join(volatile)}")
    for i in range(kills):
        folder = os.path.join(work, f"{name}-kill-{i}")
        fresh_copy(pristine, folder)
        delay = RNG.uniform(0.0, seconds)
        p = subprocess.Popen(make_cmd(folder), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                             start_new_session=True)
        time.sleep(delay)
        try:
            os.killpg(p.pid, signal.SIGKILL)  # the whole group: batch's per-trial processes too
        except ProcessLookupError:
            pass
        p.wait()
        r = sh(make_cmd(folder))
        got = tree_digest(folder)
        missing = sorted(set(a) - set(got))
        extra = sorted(set(got) - set(a))
        changed = sorted(k for k in a if k in got and k not in volatile and got[k] != a[k])
        ok = r.returncode == 0 and not missing and not extra and not changed
        detail = "" if ok else f" exit {r.returncode}; missing {missing}; extra {extra}; changed {changed}; {r.stderr[-300:]}"
        checks.check(ok, f"{name}: killed after {delay:.2f} s, rerun equals the uninterrupted run{detail}")


def full_disk(checks, mvtrack, pristine, work):
    folder = os.path.join(work, "full-disk")
    fresh_copy(pristine, folder)
    r = sh([mvtrack, "--quiet", "track", folder])
    checks.check(r.returncode == 0, "full disk: first track run exits 0")
    before = tree_digest(folder)
    traj = [k for k in before if k.endswith(".3dtrajetories.yaml")]
    limit = 64 * 1024  # far below the trajectories file, far above anything read

    def limit_writes():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # EFBIG instead of a signal, as ENOSPC would be
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    r = subprocess.run([mvtrack, "track", folder], capture_output=True, text=True, errors="replace",
                       preexec_fn=limit_writes, timeout=600)
    out = r.stdout + r.stderr
    checks.check(r.returncode == 1, f"full disk: track exits 1 (got {r.returncode})")
    checks.check("internal error" not in out and ".3dtrajetories." in out,
                 f"full disk: the message names the output it could not write: {out.strip().splitlines()[-1:] }")
    after = tree_digest(folder)
    changed = sorted(k for k in set(before) | set(after) if before.get(k) != after.get(k))
    checks.check(not changed, f"full disk: earlier outputs intact ({len(traj)} trajectories file, "
                              f"{len(before)} files compared; changed, added or lost: {changed})")


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    mvtrack = os.path.abspath(sys.argv[1])
    work = os.path.abspath(sys.argv[2])
    kills = int(sys.argv[3]) if len(sys.argv) > 3 else 7
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    checks = Checks()
    # One trial with true poses (for track), one to calibrate too (for run), a small dataset (batch).
    trial = os.path.join(work, "pristine-trial")
    simulate(mvtrack, trial, 920, 7, 40)
    prefix = "s920t01.mocap.objecttracking"
    shutil.copy(os.path.join(trial, prefix + ".cameraposes.groundtruth.yaml"),
                os.path.join(trial, prefix + ".cameraposes.yaml"))
    run_trial = os.path.join(work, "pristine-run")
    simulate(mvtrack, run_trial, 921, 8, 40)
    dataset = os.path.join(work, "pristine-data")
    for s in (922, 923, 924):
        simulate(mvtrack, os.path.join(dataset, f"s{s}", "t01"), s, s, 10)
    kill_scenario(checks, "track", trial, work, lambda f: [mvtrack, "--quiet", "track", f], kills)
    kill_scenario(checks, "run", run_trial, work, lambda f: [mvtrack, "--quiet", "run", f, "--no-images"], kills)
    kill_scenario(checks, "batch", dataset, work, lambda f: [mvtrack, "--quiet", "batch", f, "--jobs", "2"], kills)
    full_disk(checks, mvtrack, trial, work)
    for f in checks.failed:
        print("FAILED:", f)
    print(f"faults: {checks.passed} passed, {len(checks.failed)} failed")
    return 1 if checks.failed else 0


if __name__ == "__main__":
    sys.exit(main())
