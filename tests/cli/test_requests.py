"""Each stage command and its request agree: the same options, the same defaults, one-line errors.

The typer signature repeats the request's defaults for ``--help``; here the two are
compared, so an option added to one and not the other, or a default changed in one
place only, fails before a user meets it.
"""

from __future__ import annotations

from pathlib import Path

import pytest
import typer

from maintplan_cli.cli.main import app
from maintplan_cli.pipeline.stages import CHAIN, load
from maintplan_cli.runner import make_request
from maintplan_cli.sequence.request import SequenceRequest

CLI_ONLY = {"quiet", "json_"}  # the command's own presentation switches


def _command(name: str):
    return typer.main.get_command(app).get_command(None, name)


@pytest.mark.parametrize("stage", CHAIN, ids=[s.name for s in CHAIN])
def test_command_options_are_the_request_fields(stage):
    cls = load(stage.request)
    cmd = _command(stage.cmd)
    seen = set()
    for p in cmd.params:
        if p.name in CLI_ONLY or p.name == "help":
            continue
        if p.param_type_name == "argument":
            field = p.name.rstrip("_")
            assert field in cls.positional, (stage.name, p.name)
        else:
            longs = [o for o in p.opts if o.startswith("--")]
            field = next((cls.field_of(o) for o in longs if cls.field_of(o)), None)
            assert field is not None, f"{stage.cmd} {longs}: no field of {cls.__name__}"
            assert cls.flag(field) in longs, (cls.flag(field), longs)
        seen.add(field)
        info = cls.model_fields[field]
        if info.is_required() or p.required:
            continue
        default = p.default
        if isinstance(default, tuple):
            default = list(default) or None
        # the command's default, validated as the request validates it ('10' seconds is 10.0)
        required = {n: "x" for n, f in cls.model_fields.items() if f.is_required()}
        got = getattr(cls(**required, **{field: default}), field)
        assert got == info.default, f"{stage.cmd} {field}: command default {default!r}, request {info.default!r}"
    assert seen == set(cls.model_fields), f"{cls.__name__} fields without an option: {set(cls.model_fields) - seen}"


def test_argv_round_trips_through_the_command_line():
    req = SequenceRequest(output=Path("s.json"), mpset=Path("m.json"), solver="dp", speed=0.5, seed=4)
    assert req.argv() == ["m.json", "--output", "s.json", "--solver", "dp", "--speed", "0.5", "--seed", "4"]


def test_bad_values_name_the_option_or_the_config_key():
    from maintplan_cli.errors import InputError, UsageError

    with pytest.raises(UsageError, match=r"^--speed: Input should be a valid number"):
        make_request(SequenceRequest, {"output": "s.json", "speed": "fast"})
    with pytest.raises(InputError, match=r"^run.yaml: data.stages.sequence.options.speed: "):
        make_request(SequenceRequest, {"output": "s.json", "speed": "fast"},
                     where="run.yaml: data.stages.sequence.options")
    with pytest.raises(UsageError, match=r"^--sped: not an option"):
        make_request(SequenceRequest, {"output": "s.json", "sped": 1})
