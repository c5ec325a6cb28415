#!/usr/bin/env python3
"""The layer check fails where it should: on a copy of the tree it passes, then fails for a
module that includes a module it does not link, for a header include linked PRIVATE, and for
a stale layer table (python3 standard library only)."""

import pathlib
import shutil
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent
SCRIPT = ROOT / "scripts" / "check_layers.py"


def check(root):
    r = subprocess.run([sys.executable, str(SCRIPT), "--root", str(root)], capture_output=True, text=True)
    return r.returncode, r.stdout


def expect(condition, message):
    if not condition:
        print("FAILED:", message)
        sys.exit(1)


def main():
    with tempfile.TemporaryDirectory() as tmp:
        root = pathlib.Path(tmp)
        shutil.copytree(ROOT / "src", root / "src")
        (root / "docs").mkdir()
        shutil.copy(ROOT / "docs" / "architecture.md", root / "docs" / "architecture.md")
        rc, out = check(root)
        expect(rc == 0, f"the copy of the tree should pass:\n{out}")

        source = root / "src" / "mvtrack" / "camera" / "camera.cc"
        original = source.read_text()
        source.write_text('#include "mvtrack/io/trial.h"\n' + original)
        rc, out = check(root)
        expect(rc == 1 and "camera: includes mvtrack/io/ but does not link mvtrack_io" in out, out)
        source.write_text(original)

        header = root / "src" / "mvtrack" / "image" / "image.h"
        original = header.read_text()
        header.write_text(original.replace("#include <cstdint>", '#include <cstdint>\n#include "mvtrack/util/error.h"'))
        rc, out = check(root)
        expect(rc == 1 and "image: a header includes mvtrack/util/: link mvtrack_util PUBLIC" in out, out)
        header.write_text(original)

        doc = root / "docs" / "architecture.md"
        doc.write_text(doc.read_text().replace("| 0 | `util` |", "| 1 | `util` |"))
        rc, out = check(root)
        expect(rc == 1 and "the layer table differs from the code" in out, out)
    print("check_layers_test: ok")


if __name__ == "__main__":
    main()
