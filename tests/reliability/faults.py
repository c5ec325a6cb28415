#!/usr/bin/env python3
"""Fault injection against the mvtrack CLI (issue 16):

1. kill -9 at random moments of `track`, `run` and `batch` (KILLS times each, seeded): a rerun
   must finish with outputs byte-identical to an uninterrupted run, and no temporary file may
   be left behind. Files that differ between two uninterrupted runs (stage timings) are
   compared by name only, and listed.
2. A full disk (RLIMIT_FSIZE: writes past the limit fail with EFBIG, as on a full file system):
   `track` fails with exit 1 and a message naming the file it could not write, and every output
   of an earlier run is still intact.
3. A read-only trial folder, for `track`, `run --force` and `detect --force` over the outputs of
   an earlier complete run: exit 1 with a message naming a path in the folder and the system's
   reason, never "internal error", every earlier output byte-identical. Three ways:
     read-only mount    a read-only bind mount of the folder in a private mount namespace
                        (`unshare -m`; `unshare -rm`, a user namespace, without root):
                        "Read-only file system", whoever runs it;
     folder 555         the folder chmod 555, the command run as its unprivileged owner
                        (as root: as `nobody`, since chmod does not stop root): "Permission denied";
     outputs 444        the earlier outputs chmod 444 in a writable folder, same user:
                        "Permission denied" (a rename would replace them whatever their mode).
   A way this machine cannot provide (no namespaces, no unprivileged user) is skipped and said so.

Usage: faults.py MVTRACK WORK_DIR [KILLS] [--model ONNX]   (--model: also the `detect` checks)
Prints one line per check and a closing 'N passed, N failed'.
"""
import hashlib
import os
import pwd
import re
import random
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time

from checks import Checks  # tests/reliability/checks.py, beside this script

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


# Makes the folder $1 read-only in this mount namespace, then runs the rest of the arguments.
RO_MOUNT_SH = 'd=$1; shift; mount --bind "$d" "$d" && mount -o remount,bind,ro "$d" && exec "$@"'


def read_only_mount_prefix():
    """The command prefix that runs a command with a folder mounted read-only, or (None, why)."""
    probe = tempfile.mkdtemp(prefix="mvtrack_ro_probe_")
    tried = []
    try:
        for prefix in (["unshare", "-m", "--propagation", "private"],
                       ["unshare", "-r", "-m", "--propagation", "private"]):
            cmd = prefix + ["sh", "-c", RO_MOUNT_SH, "sh", probe, "sh", "-c", 'touch "$0/x"', probe]
            try:
                r = sh(cmd)
            except FileNotFoundError:
                return None, "no unshare command"
            if r.returncode != 0 and "Read-only file system" in r.stderr and not os.path.exists(
                    os.path.join(probe, "x")):
                return prefix, ""
            tried.append(f"{' '.join(prefix)}: {(r.stderr.strip().splitlines() or ['?'])[-1]}")
        return None, "; ".join(tried)
    finally:
        shutil.rmtree(probe, ignore_errors=True)


def unprivileged_user():
    """(uid, gid) to run a command as, such that chmod applies to it, or (None, why)."""
    if os.geteuid() != 0:
        return (os.geteuid(), os.getegid()), ""
    try:
        nobody = pwd.getpwnam("nobody")
    except KeyError:
        return None, "running as root and there is no user 'nobody'"
    return (nobody.pw_uid, nobody.pw_gid), ""


def as_user(user):
    if user is None or (user[0] == os.geteuid()):
        return None

    def drop():
        os.setgroups([])
        os.setgid(user[1])
        os.setuid(user[0])
    return drop


def chown_tree(root, user):
    if os.geteuid() != 0:
        return
    for d, dirs, names in os.walk(root):
        for n in [d] + [os.path.join(d, x) for x in names]:
            os.chown(n, *user)


def chmod_tree(root, mode_dirs, mode_files, only=None):
    for d, _, names in os.walk(root, topdown=False):
        for n in names:
            p = os.path.join(d, n)
            if only is None or os.path.relpath(p, root) in only:
                os.chmod(p, mode_files)
        if only is None:
            os.chmod(d, mode_dirs)


def read_only(checks, mvtrack, scenarios, work):
    """Each scenario: (name, pristine folder after a complete run, make_cmd(folder), outputs)."""
    mount, mount_why = read_only_mount_prefix()
    user, user_why = unprivileged_user()
    if user is not None:  # the unprivileged user must reach the binary and the work folder
        r = subprocess.run([mvtrack, "--version"], capture_output=True, text=True, preexec_fn=as_user(user))
        probe = os.path.join(work, "user-probe")
        os.makedirs(probe, exist_ok=True)
        chown_tree(probe, user)
        w = subprocess.run(["sh", "-c", f'touch "{probe}/x"'], capture_output=True, text=True,
                           preexec_fn=as_user(user))
        if r.returncode != 0 or w.returncode != 0:
            user, user_why = None, f"user {user[0]} cannot run {mvtrack} or write in {work}: {r.stderr}{w.stderr}"
    if mount is None:
        print(f"skip read-only mount checks: no private read-only mount is possible here ({mount_why})")
    if user is None:
        print(f"skip permission checks (folder 555, outputs 444): {user_why}")
    for name, pristine, make_cmd, outputs in scenarios:
        ways = []
        if mount is not None:
            ways.append(("read-only mount", "Read-only file system"))
        if user is not None:
            ways.append(("folder 555", "Permission denied"))
            if outputs:
                ways.append(("outputs 444", "Permission denied"))
        for way, reason in ways:
            folder = os.path.join(work, f"ro-{name}-{way.split()[0]}-{way.split()[1]}")
            fresh_copy(pristine, folder)
            before = tree_digest(folder)
            preexec = None
            cmd = make_cmd(folder)
            if way == "read-only mount":
                cmd = mount + ["sh", "-c", RO_MOUNT_SH, "sh", folder] + cmd
            else:
                chown_tree(folder, user)
                preexec = as_user(user)
                if way == "folder 555":
                    chmod_tree(folder, 0o555, 0o444)
                else:
                    chmod_tree(folder, 0o755, 0o444, only=set(outputs))
            r = subprocess.run(cmd, capture_output=True, text=True, errors="replace", timeout=600, preexec_fn=preexec)
            if way != "read-only mount":
                chmod_tree(folder, 0o755, 0o644)  # to compare and remove it
            out = (r.stdout + r.stderr).strip()
            last = out.splitlines()[-1] if out else ""
            checks.check(r.returncode == 1, f"{way}: {name} exits 1 (got {r.returncode}): {last}")
            checks.check("internal error" not in out and reason in last and folder in last,
                         f"{way}: {name}: the message names a path in the folder and '{reason}'")
            after = tree_digest(folder)
            # In a writable folder the stage may still drop its old summary (.mvtrack/): compare
            # what was made read-only there, everything elsewhere.
            compared = set(outputs) if way == "outputs 444" else set(before) | set(after)
            changed = sorted(k for k in compared if before.get(k) != after.get(k))
            others = sorted(k for k in set(before) | set(after) if k not in compared and before.get(k) != after.get(k))
            note = f"; elsewhere changed: {others}" if others else ""
            checks.check(not changed, f"{way}: {name}: earlier outputs byte-identical ({len(compared)} files "
                                      f"compared; changed, added or lost: {changed}){note}")


def read_only_scenarios(mvtrack, work, trial, run_trial, model):
    """Folders after a complete run of each command, to be run again read-only."""
    # A first run: nothing to replace yet, the temporary file cannot be created.
    out = [("track-first", trial, lambda f: [mvtrack, "track", f], [])]
    done = os.path.join(work, "ro-pristine-track")
    fresh_copy(trial, done)
    r = sh([mvtrack, "--quiet", "track", done])
    if r.returncode != 0:
        sys.exit(f"track failed: {r.stdout}{r.stderr}")
    out.append(("track", done, lambda f: [mvtrack, "track", f],
                [k for k in tree_digest(done) if ".3dtrajetories." in k]))
    done = os.path.join(work, "ro-pristine-run")
    fresh_copy(run_trial, done)
    r = sh([mvtrack, "--quiet", "run", done, "--no-images"])
    if r.returncode != 0:
        sys.exit(f"run failed: {r.stdout}{r.stderr}")
    out.append(("run", done, lambda f: [mvtrack, "run", f, "--no-images", "--force"],
                [k for k in tree_digest(done) if not k.startswith(".mvtrack/")]))
    if model is None:
        print("skip read-only detect checks: no --model given")
        return out
    done = os.path.join(work, "ro-pristine-detect")
    shutil.rmtree(done, ignore_errors=True)
    r = sh([mvtrack, "--quiet", "simulate", done, "--duration", "1", "--objects", "2", "--seed", "9",
            "--session", "925", "--trial", "1", "--render-videos"])
    if r.returncode != 0:
        sys.exit(f"simulate --render-videos failed: {r.stdout}{r.stderr}")
    detect = lambda f: [mvtrack, "detect", f, "--model", model, "--camera", "ceiling", "--force"]
    r = sh(detect(done))
    if r.returncode != 0:
        sys.exit(f"detect failed: {r.stdout}{r.stderr}")
    out.append(("detect", done, detect, [k for k in tree_digest(done) if k.endswith(".ceiling.yolodetections.yaml")]))
    return out


def main():
    args = sys.argv[1:]
    model = None
    if "--model" in args:
        i = args.index("--model")
        model = os.path.abspath(args[i + 1])
        del args[i:i + 2]
    if len(args) < 2:
        sys.exit(__doc__)
    mvtrack = os.path.abspath(args[0])
    work = os.path.abspath(args[1])
    kills = int(args[2]) if len(args) > 2 else 7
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
    read_only(checks, mvtrack, read_only_scenarios(mvtrack, work, trial, run_trial, model), work)
    for f in checks.failed:
        print("FAILED:", f)
    print(f"faults: {checks.passed} passed, {len(checks.failed)} failed")
    return 1 if checks.failed else 0


if __name__ == "__main__":
    sys.exit(main())
