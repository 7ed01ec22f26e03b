"""TSPLIB reader: the SOP leading DIMENSION token, hand-checked ESC07 entries, bad files."""

from __future__ import annotations

import numpy as np
import pytest

from maintplan_cli.errors import InputError
from maintplan_cli.sequence.tsplib import read_tsplib


def test_esc07_hand_checked_entries(shared_data):
    p = read_tsplib(shared_data / "tsplib" / "sop" / "ESC07.sop")
    assert p.n == 9 and p.kind == "sop"
    # row 2 of the file (node 2): "-1 0 100 200 75 0 300 100 0"
    assert p.costs[1, 2] == 100 and p.costs[1, 3] == 200 and p.costs[1, 4] == 75 and p.costs[1, 6] == 300
    # row 4 (node 4): "-1 700 800 0 550 700 900 800 0"
    assert p.costs[3, 1] == 700 and p.costs[3, 6] == 900
    # row 6 (node 6): "-1 -1 100 200 -1 0 -1 -1 0": nodes 1, 2, 5, 7, 8 come before node 6
    assert set(np.nonzero(p.before[:, 5])[0].tolist()) == {0, 1, 4, 6, 7}
    assert p.costs[5, 1] >= p.big  # 6 -> 2 would put 2 after 6
    assert p.costs[0, 8] == 1_000_000  # start -> end arc kept as written
    assert p.before[:8, 8].all()  # every node precedes the end


def _write(tmp_path, text):
    f = tmp_path / "bad.sop"
    f.write_text(text)
    return f


HEAD = "NAME: t\nTYPE: SOP\nDIMENSION: {d}\nEDGE_WEIGHT_TYPE: EXPLICIT\nEDGE_WEIGHT_FORMAT: FULL_MATRIX\nEDGE_WEIGHT_SECTION\n"
ROWS = "0 1 2\n-1 0 3\n-1 -1 0\n"


def test_small_sop_round_trip(tmp_path):
    p = read_tsplib(_write(tmp_path, HEAD.format(d=3) + "3\n" + ROWS + "EOF\n"))
    assert p.costs[0, 1] == 1 and p.costs[1, 2] == 3 and p.before[0, 1] and p.before[1, 2]


def test_wrong_dimension_names_line(tmp_path):
    with pytest.raises(InputError, match=r"bad.sop:3: DIMENSION is 4 but .* 3x3"):
        read_tsplib(_write(tmp_path, HEAD.format(d=4) + "4\n" + ROWS + "EOF\n"))


def test_missing_leading_token(tmp_path):
    with pytest.raises(InputError, match=r"bad.sop:7: SOP matrix must start with the DIMENSION token 3"):
        read_tsplib(_write(tmp_path, HEAD.format(d=3) + ROWS + "EOF\n"))


def test_non_square_row_names_line(tmp_path):
    with pytest.raises(InputError, match=r"bad.sop:10: row has 2 entries, expected 3"):
        read_tsplib(_write(tmp_path, HEAD.format(d=3) + "3\n0 1 2\n-1 0 3\n-1 0\nEOF\n"))


def test_negative_cost(tmp_path):
    with pytest.raises(InputError, match=r"bad.sop:9: negative cost -5"):
        read_tsplib(_write(tmp_path, HEAD.format(d=3) + "3\n0 1 2\n-1 0 -5\n-1 -1 0\nEOF\n"))


def test_precedence_cycle(tmp_path):
    # node 2 after node 3 and node 3 after node 2
    with pytest.raises(InputError, match=r"precedence cycle: (2 -> 3 -> 2|3 -> 2 -> 3)"):
        read_tsplib(_write(tmp_path, HEAD.format(d=4) + "4\n0 1 2 3\n-1 0 -1 1\n-1 -1 0 1\n-1 -1 -1 0\nEOF\n"))
