"""Compare the artifacts of two run folders, byte for byte apart from ``timing``.

``python -m tests.pipeline.artifact_diff A B`` prints one line per difference and exits
1 when there is any. JSON artifacts are compared as their text with the top-level
``timing`` object removed (the only part allowed to differ between two runs), and the
recorded hashes of upstream artifacts of the run taken without their timing; other
files (program.mpl, scene.glb) byte for byte. ``report.html`` shows stage times and is
compared with every number in its timing columns masked. Logs and the run manifest are
the run's bookkeeping, not artifacts, and are left out.
"""

from __future__ import annotations

import hashlib
import json
import re
import sys
from pathlib import Path

SKIP = {".maintplan-run.json", ".maintplan-run.json.lock"}


def without_timing(text: str, folder: Path | None = None) -> str:
    """An artifact's JSON text with its top-level ``timing`` emptied (the rest untouched).

    With ``folder`` (where the artifact lies), the recorded sha256 of an input that is
    itself a JSON artifact of that folder is replaced by the hash of that input without
    its timing: an upstream artifact's timing changes its bytes, and so its hash, on
    every run, while everything else about it may be the same.
    """
    doc = json.loads(text)
    if isinstance(doc, dict) and "timing" in doc:
        doc["timing"] = {}
    if folder is not None and isinstance(doc, dict):
        for ref in doc.get("inputs") or []:
            up = (folder / str(ref.get("path", ""))).resolve()
            if up.parent == folder.resolve() and up.suffix == ".json" and up.is_file():
                ref["sha256"] = "timing-free:" + hashlib.sha256(without_timing(up.read_text(), folder).encode()).hexdigest()
    return json.dumps(doc, sort_keys=False, indent=2)


def _mask_report(text: str) -> str:
    # the Stages table's "time (s)" cell (after the artifact's name) and the summaries' time_s are timings
    text = re.sub(r'(<td>[^<]+\.(?:json|mpl)</td>)<td class="n">[^<]*</td>', r'\1<td class="n">T</td>', text)
    return re.sub(r"time_s=[0-9.e-]+", "time_s=T", text)


def differences(a: Path, b: Path) -> list[str]:
    """What differs between the artifacts of folders ``a`` and ``b`` (empty: identical apart from timing)."""
    names = sorted({p.name for p in a.iterdir() if p.is_file()} | {p.name for p in b.iterdir() if p.is_file()})
    out = []
    for name in names:
        if name in SKIP:
            continue
        pa, pb = a / name, b / name
        if not pa.exists() or not pb.exists():
            out.append(f"{name}: only in {a if pa.exists() else b}")
            continue
        ba, bb = pa.read_bytes(), pb.read_bytes()
        if ba == bb:
            continue
        if name.endswith(".json"):
            ta, tb = without_timing(ba.decode(), a), without_timing(bb.decode(), b)
            if ta == tb:
                continue
            la, lb = ta.splitlines(), tb.splitlines()
            first = next((i for i, (x, y) in enumerate(zip(la, lb)) if x != y), min(len(la), len(lb)))
            out.append(f"{name}: differs at line {first + 1}: {la[first:first + 1]} vs {lb[first:first + 1]}")
        elif name == "report.html" and _mask_report(ba.decode()) == _mask_report(bb.decode()):
            continue
        else:
            out.append(f"{name}: {len(ba)} vs {len(bb)} bytes, contents differ")
    return out


def main(argv: list[str]) -> int:
    diffs = differences(Path(argv[0]), Path(argv[1]))
    for d in diffs:
        print(d)
    print("identical apart from timing" if not diffs else f"{len(diffs)} artifact(s) differ")
    return 1 if diffs else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
