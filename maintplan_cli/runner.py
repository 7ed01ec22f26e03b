"""What every stage runner shares: the request, the result, the log and the one ending.

A stage is one call, ``run_<stage>(request, log=...) -> StageResult``, in
``maintplan_cli/<stage>/run.py``. The command line (``cli/<stage>.py``), the run config
(``maintplan run``) and ``maintplan batch`` all build the stage's request and make that
call; none of them calls another. So the same options give the same artifact, byte for
byte, whichever way the stage was started.

Requests are pydantic models and the natural home of option validation: a range or a
choice belongs on the field (``Field(gt=0)``, ``Literal[...]``), where it serves the CLI,
the run config and batch alike. :func:`make_request` turns a pydantic error into one line
that names the option the way the user wrote it (``--p-trust`` on the command line,
``run.yaml: data.stages.fuse.options.p_trust`` in a config).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar, TypeVar

from pydantic import BaseModel, ConfigDict, ValidationError

from maintplan_cli.artifacts.io import write_artifact
from maintplan_cli.errors import InputError, UsageError

R = TypeVar("R", bound="StageRequest")


class StageRequest(BaseModel):
    """Every option of one stage, with its unit in the field's description or name (SI).

    Field names are the long option names with ``_`` for ``-`` (``p_trust`` is
    ``--p-trust``); :attr:`flags` names the exceptions. :attr:`positional` lists the
    fields the command line takes as arguments, in order. Defaults live here once; the
    typer signature repeats them for ``--help``, and ``tests/cli`` checks the two agree.
    """

    # no option is NaN or infinite (--time-limit 1e400 is a typo, not "no limit")
    model_config = ConfigDict(extra="forbid", frozen=True, arbitrary_types_allowed=True, allow_inf_nan=False)

    positional: ClassVar[tuple[str, ...]] = ()
    # fields that name files the stage writes, and output folders; every other path is read
    outputs: ClassVar[tuple[str, ...]] = ("output", "emit_model", "export_npy", "export_binvox", "export_octomap",
                                          "png", "trace")
    folders: ClassVar[tuple[str, ...]] = ("plot",)
    flags: ClassVar[dict[str, str]] = {"fmt": "--format"}
    negations: ClassVar[dict[str, str]] = {}  # bool field -> its off switch when not --no-<name>

    @classmethod
    def flag(cls, name: str) -> str:
        """The long option of field ``name`` (``p_trust`` -> ``--p-trust``)."""
        return cls.flags.get(name) or "--" + name.replace("_", "-")

    @classmethod
    def field_of(cls, option: str) -> str | None:
        """The field of a long option, or None (``--p-trust`` -> ``p_trust``)."""
        for name in cls.model_fields:
            if cls.flag(name) == option:
                return name
        return None

    def check_paths(self) -> None:
        """Before any work: every output writable and none of the inputs, output folders not files.

        Raises InputError naming the option and the path (see ``artifacts.io.check_output``).
        """
        from maintplan_cli.artifacts.io import check_output

        reads: list[Path] = []
        writes: list[tuple[str, Path]] = []
        for name in type(self).model_fields:
            v = getattr(self, name)
            paths = [x for x in (v if isinstance(v, (list, tuple)) else [v]) if isinstance(x, Path)]
            if name in self.outputs:
                writes += [(name, x) for x in paths]
            elif name in self.folders:
                for x in paths:
                    if x.exists() and not x.is_dir():
                        raise InputError(f"{self.flag(name)} {x}: is a file, expected a folder")
            else:
                reads += paths
        for i, (name, path) in enumerate(writes):
            option = "-o" if name == "output" else self.flag(name)
            check_output(path, reads + [p for j, (_, p) in enumerate(writes) if j != i], option=option)

    def argv(self) -> list[str]:
        """The command-line arguments that give this request (positionals, then options not at default)."""
        out: list[str] = []
        for name in self.positional:
            v = getattr(self, name)
            if v is not None:
                out.append(str(v))
        for name, info in type(self).model_fields.items():
            if name in self.positional:
                continue
            v = getattr(self, name)
            if v == info.default and name != "seed":
                continue
            flag = self.flag(name)
            if isinstance(v, bool):
                out.append(flag if v else self.negations.get(name, "--no-" + flag[2:]))
            elif isinstance(v, (list, tuple)):
                for item in v:
                    out += [flag, str(item)]
            elif v is not None:
                out += [flag, f"{v:g}" if isinstance(v, float) else str(v)]
        return out


def make_request(cls: type[R], values: Mapping[str, Any], *, where: str | None = None) -> R:
    """Validate ``values`` into ``cls``; a bad value becomes one line naming the option.

    ``where`` is None for the command line (errors say ``--option`` and are usage
    errors, exit 2: an unknown option, a bad value or options that do not fit together)
    or the key path of a config's options (``run.yaml: data.stages.fuse.options``),
    whose errors name ``<where>.<field>`` and are bad input (exit 1: the file is wrong).
    """
    unknown = sorted(set(values) - set(cls.model_fields))
    if unknown:
        known = ", ".join(sorted(n for n in cls.model_fields if n not in cls.positional))
        if where is None:
            raise UsageError(f"{cls.flag(unknown[0])}: not an option of this command (known: {known})")
        raise InputError(f"{where}.{unknown[0]}: unknown option (known: {known})")
    error = UsageError if where is None else InputError
    try:
        return cls(**values)
    except ValidationError as exc:
        err = exc.errors()[0]
        name = str(err["loc"][0]) if err.get("loc") else "?"
        label = cls.flag(name) if where is None else f"{where}.{name}"
        more = f" (+{exc.error_count() - 1} more)" if exc.error_count() > 1 else ""
        raise error(f"{label}: {err['msg']} (got {err.get('input')!r}){more}") from None
    except InputError as exc:  # a validator's own check across options (--p-reject below --p-trust)
        if where is None:
            raise UsageError(str(exc)) from None
        raise


class Log:
    """Where a runner's messages go: progress and notes (``info``), ``warn`` and the closing ``done``.

    The default drops them. Messages are plain text, never markup.
    """

    def info(self, msg: str) -> None:
        """A note or a progress line."""

    def warn(self, msg: str) -> None:
        """Something the user should look at; the stage goes on."""

    def step(self, msg: str, index: int, total: int) -> None:
        """Item ``index`` (1-based) of ``total`` begins (``planning q3``): a progress line here,
        a progress bar on a terminal (the command line's log)."""
        self.info(msg)

    def done(self, label: str, msg: str) -> None:
        """The stage's closing line: ``label`` (``ok``, ``fused``, ...) and what it wrote."""


class Collect(Log):
    """A log that keeps the messages (``lines``: ``level: text``), for the pipeline's stage logs."""

    def __init__(self) -> None:
        self.lines: list[str] = []

    def info(self, msg: str) -> None:
        self.lines.append(msg)

    def warn(self, msg: str) -> None:
        self.lines.append(f"warning: {msg}")

    def done(self, label: str, msg: str) -> None:
        self.lines.append(f"{label} {msg}")


class Callback(Log):
    """A log whose ``info`` lines go to one function (``progress=print``); warnings too, prefixed."""

    def __init__(self, fn: Callable[[str], None]) -> None:
        self.fn = fn

    def info(self, msg: str) -> None:
        self.fn(msg)

    def warn(self, msg: str) -> None:
        self.fn(f"warning: {msg}")

    def done(self, label: str, msg: str) -> None:
        self.fn(f"{label} {msg}")


SILENT = Log()


@dataclass
class StageResult:
    """What a runner made: the artifact it wrote (None for text outputs), where, and its summary.

    ``summary`` is the stage's ``--json`` object: counts and names, never timings.
    """

    output: Path | None
    artifact: BaseModel | None
    summary: dict[str, Any] = field(default_factory=dict)


def finish(output: Path, artifact: BaseModel, summary: dict[str, Any], *, fmt: str | None = None,
           log: Log = SILENT, label: str = "ok", message: str = "") -> StageResult:
    """The one ending of a stage: write the artifact atomically, say so, return the result."""
    write_artifact(output, artifact, fmt=fmt)
    if message:
        log.done(label, message)
    return StageResult(output=Path(output), artifact=artifact, summary=summary)
