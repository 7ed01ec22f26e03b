"""A picture of a report page, taken by headless Chromium (Debian's ``chromium``).

``python -m maintplan_cli.pipeline.snapshot REPORT.html PICTURE.png [WIDTH HEIGHT]`` is what
``make report-picture`` runs to regenerate the picture committed beside the valve sample
(``sample_assemblies/valve/report.png``, shown in the README) from ``make demo``'s report.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from maintplan_cli.errors import InputError

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync", "--hide-scrollbars"]


def chromium() -> str:
    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    if exe is None:
        raise InputError("chromium is not installed (Debian: apt-get install -y chromium)")
    return exe


def snapshot(page: Path, picture: Path, size: tuple[int, int] = (1000, 1400)) -> None:
    """Screenshot ``page`` (an HTML file) at ``size`` pixels into ``picture`` (PNG), atomically."""
    from maintplan_cli.artifacts.io import atomic_write_bytes

    if not Path(page).is_file():
        raise InputError(f"{page}: no such report (run make demo first)")
    with tempfile.TemporaryDirectory() as tmp:
        shot = Path(tmp) / "shot.png"
        r = subprocess.run([chromium(), *FLAGS, f"--user-data-dir={tmp}/profile", f"--screenshot={shot}",
                            f"--window-size={size[0]},{size[1]}", Path(page).resolve().as_uri()],
                           capture_output=True, text=True, timeout=180)
        if r.returncode != 0 or not shot.exists():
            raise InputError(f"chromium could not take the picture: {r.stderr.strip()[-300:]}")
        atomic_write_bytes(picture, shot.read_bytes())


def main(argv: list[str]) -> int:
    from maintplan_cli.errors import MaintplanError

    if len(argv) not in (2, 4):
        sys.stderr.write("usage: python -m maintplan_cli.pipeline.snapshot REPORT.html PICTURE.png [WIDTH HEIGHT]\n")
        return 2
    size = (int(argv[2]), int(argv[3])) if len(argv) == 4 else (1000, 1400)
    try:
        snapshot(Path(argv[0]), Path(argv[1]), size)
    except MaintplanError as e:  # the one-line error style of the CLI, without importing it
        sys.stderr.write(f"error: {e}\n")
        return getattr(e, "exit_code", 1)
    print(f"ok {argv[1]}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
