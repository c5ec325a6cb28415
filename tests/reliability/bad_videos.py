#!/usr/bin/env python3
"""Broken videos against the mvtrack CLI (issue 16). A simulated trial's rendered videos (2 s,
60 frames per camera, mp4v with a key frame every 12 frames) are damaged three ways:

  ceiling     frames 30-32 overwritten with zeros in the middle of the file (the mp4 sample
              table says where each frame lies);
  back        index moved to the front (as `-movflags faststart` writes it), then the file
              cut at 60 %: the video opens, says 60 frames, and ends early;
  table-top   cut at 60 % as recorded (the index at the end is lost): it does not open.

and then:
1. `mvtrack detect` goes on past the damage: exit 1 naming table-top's video alone, every
   other camera's detections written; the clean cameras' files byte-identical to a run on the
   undamaged videos; ceiling's frames 30-32 (unreadable) and 33-35 (predicted from them) empty,
   every other frame equal to the clean run's; back's frames before the one its cut went
   through equal, the rest empty; each file names its skipped frames in a comment and the
   command prints them.
2. `mvtrack run --model` (table-top's video removed): exit 0, the detect stage's summary gives
   the skipped frames per camera, the run table shows their count.
3. `mvtrack view`: starts (table-top shown as a canvas, named in the summary's warnings), and
   serves the frames around the damage and a placeholder for the damaged ones (HTTP 200).

Usage: bad_videos.py MVTRACK MODEL WORK_DIR
Prints one line per check and a closing 'N passed, N failed'.
"""
import json
import os
import shutil
import signal
import struct
import subprocess
import sys
import urllib.request

import yaml

from checks import Checks  # tests/reliability/checks.py, beside this script

PREFIX = "s930t01"
OT = PREFIX + ".mocap.objecttracking"
FRAMES = 60


def sh(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, errors="replace", timeout=600, **kw)


def boxes(b, start, end):
    p = start
    while p + 8 <= end:
        size, typ = struct.unpack(">I4s", b[p:p + 8])
        if size < 8:
            raise ValueError(f"bad box at {p}")
        yield typ.decode("latin1"), p, p + size
        p += size


def find_box(b, start, end, path):
    for typ, s, e in boxes(b, start, end):
        if typ == path[0]:
            return (s, e) if len(path) == 1 else find_box(b, s + 8, e, path[1:])
    raise ValueError(f"no {path[0]} box")


STBL = ["moov", "trak", "mdia", "minf", "stbl"]


def samples(b):
    """(offset, size) of every video sample (frame) of an mp4 with one track."""
    s, e = find_box(b, 0, len(b), STBL)
    stsz = find_box(b, s + 8, e, ["stsz"])[0] + 8
    fixed, n = struct.unpack(">II", b[stsz + 4:stsz + 12])
    sizes = [fixed] * n if fixed else list(struct.unpack(f">{n}I", b[stsz + 12:stsz + 12 + 4 * n]))
    stco = find_box(b, s + 8, e, ["stco"])[0] + 8
    (chunks,) = struct.unpack(">I", b[stco + 4:stco + 8])
    offsets = struct.unpack(f">{chunks}I", b[stco + 8:stco + 8 + 4 * chunks])
    stsc = find_box(b, s + 8, e, ["stsc"])[0] + 8
    (entries,) = struct.unpack(">I", b[stsc + 4:stsc + 8])
    runs = [struct.unpack(">III", b[stsc + 8 + 12 * i:stsc + 20 + 12 * i]) for i in range(entries)]
    out, k = [], 0
    for c, off in enumerate(offsets):
        per_chunk = [spc for first, spc, _ in runs if first <= c + 1][-1]
        for _ in range(per_chunk):
            out.append((off, sizes[k]))
            off += sizes[k]
            k += 1
    return out


def zero_frames(path, frames):
    b = bytearray(open(path, "rb").read())
    table = samples(bytes(b))
    for f in frames:
        off, size = table[f]
        b[off:off + size] = bytes(size)
    open(path, "wb").write(b)


def faststart(path):
    """Moves the moov box before mdat (chunk offsets shifted by its size)."""
    b = open(path, "rb").read()
    top = list(boxes(b, 0, len(b)))
    moov = next((s, e) for t, s, e in top if t == "moov")
    m = bytearray(b[moov[0]:moov[1]])
    s, e = find_box(bytes(m), 0, len(m), STBL)
    stco = find_box(bytes(m), s + 8, e, ["stco"])[0] + 8
    (chunks,) = struct.unpack(">I", m[stco + 4:stco + 8])
    for i in range(chunks):
        at = stco + 8 + 4 * i
        (off,) = struct.unpack(">I", m[at:at + 4])
        struct.pack_into(">I", m, at, off + len(m))
    rest = b"".join(b[s:e] for t, s, e in top if t not in ("ftyp", "moov"))
    ftyp = b"".join(b[s:e] for t, s, e in top if t == "ftyp")
    open(path, "wb").write(ftyp + bytes(m) + rest)


def cut(path, fraction):
    b = open(path, "rb").read()
    open(path, "wb").write(b[:int(len(b) * fraction)])


def load(path):
    with open(path) as f:
        return {int(k): v or [] for k, v in yaml.safe_load(f).items()}


def view_checks(checks, mvtrack, trial):
    p = subprocess.Popen([mvtrack, "view", trial, "--port", "0"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True, errors="replace")
    try:
        url = p.stdout.readline().strip()
        checks.check(url.startswith("http://127.0.0.1:"), f"view: starts on the damaged trial ({url or p.stderr.read()})")
        if not url.startswith("http"):
            return
        base = url.rsplit("/view/", 1)[0]
        # The printed URL carries the run's access token; scripts send it as the cookie.
        port = base.rsplit(":", 1)[1]
        token = url.split("token=", 1)[1] if "token=" in url else ""
        cookie = {"Cookie": f"mvtrack_token_{port}={token}"}

        def get(path):
            return urllib.request.urlopen(urllib.request.Request(base + path, headers=cookie), timeout=60)

        with get("/api/trial") as r:
            summary = json.load(r)
        cams = {c["name"]: c for c in summary["cameras"]}
        warnings = summary.get("warnings", [])
        checks.check(not cams["table-top"]["video"] and any(w.startswith("table-top: ") and "cannot open the video" in w
                                                            for w in warnings),
                     f"view: table-top shows the canvas, its video named in the warnings: {warnings}")
        statuses = {}
        for camera, frame in (("ceiling", 29), ("ceiling", 31), ("ceiling", 40), ("ceiling", 30), ("back", 59),
                              ("back", 5), ("table-top", 3), ("front", 59)):
            with get(f"/api/image/{camera}/{frame}.jpg") as r:
                body = r.read()
                statuses[f"{camera}/{frame}"] = (r.status, body[:2] == b"\xff\xd8")
        checks.check(all(s == (200, True) for s in statuses.values()),
                     f"view: damaged frames are placeholders, the others pictures, all served: {statuses}")
    finally:
        p.send_signal(signal.SIGINT)
        try:
            _, err = p.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            p.kill()
            _, err = p.communicate()
    checks.check("frame 31 cannot be decoded" in err and "internal error" not in err,
                 "view: logs the frame that cannot be decoded: "
                 + next((l for l in err.splitlines() if "cannot be decoded" in l), "(none)"))


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    mvtrack, model, work = (os.path.abspath(a) for a in sys.argv[1:4])
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    checks = Checks()
    ref, bad = os.path.join(work, "ref"), os.path.join(work, "bad")
    r = sh([mvtrack, "--quiet", "simulate", ref, "--duration", "2", "--objects", "4", "--seed", "11",
            "--session", "930", "--trial", "1", "--render-videos"])
    if r.returncode != 0:
        sys.exit(f"simulate failed: {r.stdout}{r.stderr}")
    for n in os.listdir(ref):
        if n.endswith(".yolodetections.yaml"):
            os.remove(os.path.join(ref, n))
    shutil.copytree(ref, bad)
    detect = [mvtrack, "detect", "--model", model, "--threads", "1"]
    r = sh(detect + [ref])
    if r.returncode != 0:
        sys.exit(f"detect on the clean videos failed: {r.stdout}{r.stderr}")
    video = lambda d, c: os.path.join(d, f"{PREFIX}.video.{c}.data.mp4")
    dets = lambda d, c: os.path.join(d, f"{OT}.{c}.yolodetections.yaml")
    zero_frames(video(bad, "ceiling"), [30, 31, 32])
    faststart(video(bad, "back"))
    cut(video(bad, "back"), 0.6)
    cut(video(bad, "table-top"), 0.6)

    # 1. detect
    r = sh(detect + [bad])
    out = r.stdout + r.stderr
    checks.check(r.returncode == 1, f"detect: exits 1 for the video that does not open (got {r.returncode})")
    last = out.strip().splitlines()[-2:]
    checks.check("internal error" not in out and video(bad, "table-top") in " ".join(last)
                 and "cannot open the video" in " ".join(last), f"detect: the error names table-top's video: {last}")
    cameras = sorted(n.split(".")[-3] for n in os.listdir(ref) if n.endswith(".yolodetections.yaml"))
    written = sorted(c for c in cameras if os.path.exists(dets(bad, c)))
    checks.check(written == sorted(set(cameras) - {"table-top"}), f"detect: the other cameras are written: {written}")
    clean = [c for c in cameras if c not in ("ceiling", "back", "table-top")]
    same = [c for c in clean if open(dets(ref, c), "rb").read() == open(dets(bad, c), "rb").read()]
    checks.check(same == clean, f"detect: the clean cameras' files equal the undamaged run's: {same}")
    if "ceiling" in written:
        a, b = load(dets(ref, "ceiling")), load(dets(bad, "ceiling"))
        skipped = list(range(30, 36))
        checks.check(sorted(b) == list(range(FRAMES)) and all(b[f] == [] for f in skipped)
                     and all(b[f] == a[f] for f in range(FRAMES) if f not in skipped),
                     "ceiling: 60 frames, 30-35 empty, every other frame as detected on the undamaged video")
        summary = "6 of 60 frames skipped: 3 could not be decoded (30-32), 3 decoded from damaged data (33-35)"
        head = open(dets(bad, "ceiling")).readline().strip()
        checks.check(head == f"# mvtrack detect: {summary} in {PREFIX}.video.ceiling.data.mp4; written as []",
                     f"ceiling: the file says which frames were skipped: {head}")
        checks.check(f"ceiling: {summary}" in r.stdout, "ceiling: detect prints the skipped frames")
    if "back" in written:
        a, b = load(dets(ref, "back")), load(dets(bad, "back"))
        line = next((l for l in r.stdout.splitlines() if l.startswith("back: ") and "skipped" in l), "")
        end = int(line.rsplit(" ", 1)[-1]) if "the video ends at frame " in line else -1
        checks.check(sorted(b) == list(range(FRAMES)) and 15 <= end < FRAMES
                     and all(b[f] == a[f] for f in range(end - 1)) and all(b[f] == [] for f in range(end - 1, FRAMES))
                     and f"1 decoded from damaged data ({end - 1})" in line,
                     f"back: frames 0-{end - 2} as on the undamaged video, {end - 1} (cut through) and the rest "
                     f"empty and reported: {line}")

    # 2. run: the stage summary
    runs = os.path.join(work, "run")
    shutil.copytree(ref, runs)
    for n in os.listdir(runs):
        if n.endswith(".yolodetections.yaml"):
            os.remove(os.path.join(runs, n))
    os.remove(video(runs, "table-top"))
    shutil.copy(video(bad, "ceiling"), video(runs, "ceiling"))
    shutil.copy(video(bad, "back"), video(runs, "back"))
    r = sh([mvtrack, "run", runs, "--model", model, "--no-images"])
    checks.check(r.returncode == 0, f"run: exits 0 with damaged videos (got {r.returncode}) {r.stderr[-300:]}")
    path = os.path.join(runs, ".mvtrack", "detect.summary.yaml")
    summary = yaml.safe_load(open(path)) if os.path.exists(path) else {}
    total = int(summary.get("skipped_frames", -1))
    checks.check(total >= 6 + 1 and summary.get("skipped_frames.ceiling", "").startswith("6 of 60 frames skipped")
                 and "the video ends at frame" in summary.get("skipped_frames.back", ""),
                 f"run: the detect summary gives the skipped frames per camera: {summary}")
    checks.check(f"skipped_frames={total}" in r.stdout, "run: the stage table shows the count")

    # 3. view
    for c in cameras:
        if not os.path.exists(dets(bad, c)):
            shutil.copy(dets(ref, c), dets(bad, c))
    view_checks(checks, mvtrack, bad)

    for f in checks.failed:
        print("FAILED:", f)
    print(f"bad videos: {checks.passed} passed, {len(checks.failed)} failed")
    return 1 if checks.failed else 0


if __name__ == "__main__":
    sys.exit(main())
