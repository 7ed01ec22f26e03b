"""Reading never trusts the file; writing is atomic and never over an input."""

from __future__ import annotations

import base64
import json
import zlib

import numpy as np
import pytest

from maintplan_cli.artifacts.arrays import decode_array, encode_array, encode_arrays
from maintplan_cli.artifacts.io import check_inputs, read_artifact, refs, write_artifact
from maintplan_cli.artifacts.mpset import MPSet
from maintplan_cli.errors import ArtifactError, InputError
from tests.artifacts.examples import EXAMPLES


def _write(tmp_path, doc, name="a.json"):
    p = tmp_path / name
    p.write_text(json.dumps(doc) if name.endswith(".json") else doc)
    return p


def _doc(kind="maintplan.mpset"):
    return EXAMPLES[kind]().model_dump(mode="json")


def test_wrong_kind(tmp_path):
    p = _write(tmp_path, _doc("maintplan.sequence"))
    with pytest.raises(ArtifactError, match="expected 'maintplan.mpset'"):
        read_artifact(p, MPSet)


def test_newer_schema_version(tmp_path):
    d = _doc()
    d["schema_version"] = 2
    with pytest.raises(ArtifactError, match="unsupported schema_version 2"):
        read_artifact(_write(tmp_path, d))


def test_missing_and_extra_fields_name_the_path(tmp_path):
    d = _doc()
    del d["data"]["primitives"][0]["tool"]
    with pytest.raises(ArtifactError, match=r"data\.primitives\[0\]\.tool: Field required"):
        read_artifact(_write(tmp_path, d))
    d = _doc()
    d["data"]["primitives"][0]["colour"] = "red"
    with pytest.raises(ArtifactError, match=r"colour: Extra inputs"):
        read_artifact(_write(tmp_path, d))


def test_nan_rejected_in_json_and_yaml(tmp_path):
    p = tmp_path / "a.json"
    p.write_text(json.dumps(_doc()).replace('"force": 10.0', '"force": NaN'))
    with pytest.raises(ArtifactError, match="NaN"):
        read_artifact(p)
    p.write_text(json.dumps(_doc()).replace('"force": 10.0', '"force": 1e400'))  # overflows to inf
    with pytest.raises(ArtifactError, match=r"force: NaN or infinity"):
        read_artifact(p)
    y = tmp_path / "a.yaml"
    import yaml

    d = _doc()
    d["params"] = {"x": float("inf")}
    y.write_text(yaml.safe_dump(d))
    with pytest.raises(ArtifactError, match=r"params\.x: NaN or infinity"):
        read_artifact(y)


def test_truncated_and_invalid_yaml_give_line_col(tmp_path):
    p = tmp_path / "a.json"
    p.write_text(json.dumps(_doc())[:50])
    with pytest.raises(ArtifactError, match=r"a\.json:1:\d+: invalid JSON"):
        read_artifact(p)
    y = tmp_path / "a.yaml"
    y.write_text("kind: maintplan.mpset\ndata: [1, 2\n")
    with pytest.raises(ArtifactError, match=r"a\.yaml:\d+:\d+: invalid YAML"):
        read_artifact(y)


def test_yaml_is_safe_and_refuses_duplicate_keys(tmp_path):
    y = tmp_path / "a.yaml"
    y.write_text("kind: !!python/object/apply:os.system ['true']\n")
    with pytest.raises(ArtifactError, match="invalid YAML"):
        read_artifact(y)
    y.write_text("kind: maintplan.mpset\nkind: maintplan.mpset\n")
    with pytest.raises(ArtifactError, match="duplicate key 'kind'"):
        read_artifact(y)


def test_missing_file(tmp_path):
    with pytest.raises(InputError, match="no such file"):
        read_artifact(tmp_path / "nope.json")


def test_atomic_write_refuses_input_and_leaves_no_tmp(tmp_path):
    src = tmp_path / "in.json"
    write_artifact(src, EXAMPLES["maintplan.mpset"]())
    art = EXAMPLES["maintplan.sequence"]().model_copy(update={"inputs": refs(src, src)})
    with pytest.raises(InputError, match="refusing to overwrite"):
        write_artifact(src, art)
    assert read_artifact(src).kind == "maintplan.mpset"
    assert [p.name for p in tmp_path.iterdir()] == ["in.json"]


def test_check_inputs_detects_change(tmp_path):
    src = tmp_path / "in.json"
    write_artifact(src, EXAMPLES["maintplan.mpset"]())
    out = tmp_path / "out.json"
    art = EXAMPLES["maintplan.sequence"]().model_copy(update={"inputs": refs(out, src)})
    write_artifact(out, art)
    check_inputs(out, read_artifact(out).inputs)
    src.write_text(src.read_text() + " ")
    with pytest.raises(ArtifactError, match="changed since"):
        check_inputs(out, read_artifact(out).inputs)


@pytest.mark.parametrize("dtype", ["bool", "uint8", "int32", "float32", "float64"])
def test_encoded_arrays_exact(dtype):
    rng = np.random.default_rng(0)
    a = (rng.random((5, 6, 7)) * 100).astype(dtype)
    b = decode_array(encode_array(a))
    assert b.dtype == a.dtype and b.shape == a.shape and np.array_equal(a, b)


def test_incompressible_arrays_are_stored_plain_and_read_back_exactly():
    """Random floats skip zlib (it would cost ~10x the encode time for ~4 %); a grid still compresses."""
    noise = np.random.default_rng(1).normal(size=(4000, 3))
    enc = encode_array(noise)
    assert enc.encoding == "base64" and np.array_equal(decode_array(enc), noise)
    assert np.array_equal(enc.to_numpy(), noise) and enc.to_numpy().flags.writeable
    grid = np.zeros((64, 64, 64), np.uint8)
    grid[10:20] = 1
    enc = encode_array(grid)
    assert enc.encoding == "zlib+base64" and len(enc.data) < grid.size // 10
    assert np.array_equal(decode_array(enc), grid)
    big = np.zeros((300, 200, 150), np.float64)  # 72 MB: several chunks deflated in parallel, one stream
    big[::7] = 1.5
    (par,) = encode_arrays(big)
    assert np.array_equal(decode_array(par), big) and zlib.decompress(base64.b64decode(par.data)) == big.tobytes()
    small = np.arange(1000, dtype=np.int32).reshape(10, 100)
    assert encode_arrays(small)[0] == encode_array(small)  # one chunk: the same bytes as zlib.compress
    bad = enc.model_copy(update={"encoding": "base64"})  # a compressed payload read as plain
    with pytest.raises(ValueError, match="bytes"):
        bad.to_numpy()


def test_corrupt_array_payload(tmp_path):
    """A shape that disagrees with the payload is an error of the file when it is read (naming it), not later."""
    d = _doc("maintplan.voxelmap")
    d["data"]["log_odds"]["shape"] = [4, 4, 5]
    p = _write(tmp_path, d)
    with pytest.raises(ArtifactError, match=r"a\.json: data\.log_odds: .*payload has 256 bytes, shape \[4, 4, 5\] needs 320"):
        read_artifact(p)


def test_writer_matches_json_module_and_refuses_a_nan(tmp_path):
    """pydantic-core's JSON is the text json.dumps(indent=2) gives; a NaN set after validation is not written."""
    art = EXAMPLES["maintplan.mpset"]()
    out = tmp_path / "a.json"
    write_artifact(out, art)
    text = out.read_text()
    assert text == json.dumps(json.loads(text), indent=2, ensure_ascii=False) + "\n"
    art.data.primitives[0].force = float("nan")  # assignment skips validation
    bad = tmp_path / "b.json"
    with pytest.raises(ValueError, match="non-finite"):
        write_artifact(bad, art)
    assert not bad.exists()


def test_written_files_get_the_umask_mode(tmp_path):
    """Text and binary outputs are readable like any file the user creates (not mkstemp's 0600)."""
    import os

    from maintplan_cli.artifacts import io

    mask = os.umask(0)
    os.umask(mask)
    assert io._FILE_MODE == 0o666 & ~mask
    io.atomic_write_text(tmp_path / "a.json", "{}\n")
    io.atomic_write_bytes(tmp_path / "b.png", b"\x89PNG")
    for name in ("a.json", "b.png"):
        assert (tmp_path / name).stat().st_mode & 0o777 == 0o666 & ~mask
