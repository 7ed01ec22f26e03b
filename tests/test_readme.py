"""Every example of README.md runs as written, in a fresh folder laid out like a clone.

The ``sh`` code blocks are extracted and run line by line with bash (variables such as
``A=...`` carry over), from a temporary folder holding the repository's
``sample_assemblies`` and ``tests`` (and ``../shared`` beside it when the reference data exists), with
``maintplan`` from this checkout first on PATH. Lines that name ``../shared`` are skipped
where it is absent, and the test says which. ``make ...`` lines are the Makefile's own
targets (CI runs ``make test`` itself; ``make demo`` is ``maintplan run`` below), so they are
checked to be targets of the Makefile rather than run from inside the test suite.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import time

import pytest

from tests.conftest import REPO, SHARED_DATA

README = REPO / "README.md"


def sh_blocks(text: str) -> list[list[str]]:
    """The command lines of each ```sh block (comments and blank lines dropped, `\\` joined)."""
    blocks = []
    for body in re.findall(r"^```sh\n(.*?)^```", text, re.S | re.M):
        lines, cur = [], ""
        for raw in body.splitlines():
            line = raw.split(" # ")[0].rstrip() if not raw.lstrip().startswith("#") else ""
            if not line.strip():
                continue
            cur += line[:-1] + " " if line.endswith("\\") else line
            if not line.endswith("\\"):
                lines.append(cur.strip())
                cur = ""
        blocks.append(lines)
    return blocks


def test_readme_blocks_are_found():
    blocks = sh_blocks(README.read_text())
    commands = [ln for b in blocks for ln in b]
    assert len(blocks) >= 2 and sum(ln.startswith("maintplan") or " maintplan " in ln for ln in commands) >= 15


def test_readme_make_lines_name_makefile_targets():
    targets = set(re.findall(r"^([a-z][\w.-]*):", (REPO / "Makefile").read_text(), re.M))
    for line in (ln for b in sh_blocks(README.read_text()) for ln in b if ln.startswith("make ")):
        assert line.split()[1] in targets, line


@pytest.mark.slow
def test_every_readme_example_runs(tmp_path):
    clone = tmp_path / "clone"
    clone.mkdir()
    for folder in ("sample_assemblies", "tests"):  # what a clone holds that the examples name
        os.symlink(REPO / folder, clone / folder)
    have_shared = SHARED_DATA.is_dir()
    if have_shared:
        os.symlink(SHARED_DATA.parent, tmp_path / "shared")
    bindir = tmp_path / "bin"
    bindir.mkdir()
    exe = bindir / "maintplan"  # this checkout's maintplan, whatever is installed
    exe.write_text(f"#!/bin/sh\nexec {sys.executable} -m maintplan_cli \"$@\"\n")
    exe.chmod(0o755)
    env = {**os.environ, "PATH": f"{bindir}:{os.environ.get('PATH', '')}",
           "PYTHONPATH": os.pathsep.join([str(REPO), os.environ.get("PYTHONPATH", "")]).rstrip(os.pathsep)}
    skipped, ran, setup = [], [], []
    for block in sh_blocks(README.read_text()):
        for line in block:
            if line.startswith("make "):
                continue
            if re.fullmatch(r"[A-Z_]+=\S+", line):
                setup.append(line)
                continue
            if "../shared" in line and not have_shared:
                skipped.append(line)
                continue
            t0 = time.perf_counter()
            script = "set -euo pipefail\n" + "\n".join(setup) + "\n" + line + "\n"
            r = subprocess.run(["bash", "-c", script], cwd=clone, env=env, capture_output=True, text=True,
                               timeout=600)
            assert r.returncode == 0, f"README example failed (exit {r.returncode}): {line}\n{r.stderr[-2000:]}"
            ran.append((round(time.perf_counter() - t0, 1), line))
    assert len(ran) >= 15
    print("\n".join(f"{t:6.1f}s {ln}" for t, ln in ran))
    if skipped:
        pytest.skip(f"ran {len(ran)} README examples; skipped {len(skipped)} that name ../shared (absent): "
                    + "; ".join(skipped))

