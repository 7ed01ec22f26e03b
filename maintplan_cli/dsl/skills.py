"""The skill library: manipulation primitive -> skill primitives (paper §IV, its ref. [31]).

A YAML file (default: ``skills.yaml`` beside this module) lists, per op, the skills
to call and how their parameters bind to the statement's fields. The interpreter
instantiates them; a robot controller would execute them.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from maintplan_cli.dsl.ast import OPS
from maintplan_cli.errors import InputError

DEFAULT_SKILLS = Path(__file__).resolve().parent / "skills.yaml"
#: statement fields a skill parameter may bind to
FIELDS = ("from", "to", "via", "along", "force", "torque", "rotate", "tool", "component", "members")


@dataclass(frozen=True)
class Skill:
    name: str
    params: tuple[tuple[str, object], ...]  # (parameter, '$field' binding or a constant)


@dataclass(frozen=True)
class SkillLibrary:
    source: str
    skills: dict[str, tuple[Skill, ...]]

    def for_op(self, op: str) -> tuple[Skill, ...]:
        return self.skills.get(op, ())


def load_skills(path: str | Path | None = None) -> SkillLibrary:
    """Read and check a skill library (every op of the language needs an entry)."""
    from maintplan_cli.artifacts.io import load_document

    p = Path(path) if path is not None else DEFAULT_SKILLS
    doc = load_document(p, "yaml")
    where = str(p) if path is not None else "skills.yaml"
    if not isinstance(doc, dict) or not isinstance(doc.get("skills"), dict):
        raise InputError(f"{where}: expected a mapping with a 'skills' mapping (op -> list of skills)")
    if doc.get("version", 1) != 1:
        raise InputError(f"{where}: version: unsupported {doc.get('version')!r} (reads 1)")
    out: dict[str, tuple[Skill, ...]] = {}
    for op, entries in doc["skills"].items():
        if op not in OPS:
            raise InputError(f"{where}: skills.{op}: unknown op (use {', '.join(OPS)})")
        if not isinstance(entries, list) or not entries:
            raise InputError(f"{where}: skills.{op}: expected a non-empty list of skills")
        skills = []
        for i, e in enumerate(entries):
            if not isinstance(e, dict) or not isinstance(e.get("skill"), str):
                raise InputError(f"{where}: skills.{op}[{i}]: expected a mapping with 'skill: NAME'")
            params = e.get("params") or {}
            if not isinstance(params, dict):
                raise InputError(f"{where}: skills.{op}[{i}].params: expected a mapping")
            extra = set(e) - {"skill", "params"}
            if extra:
                raise InputError(f"{where}: skills.{op}[{i}]: unknown key {sorted(extra)[0]!r} (use skill, params)")
            for k, v in params.items():
                if isinstance(v, str) and v.startswith("$") and v[1:] not in FIELDS:
                    raise InputError(f"{where}: skills.{op}[{i}].params.{k}: unknown binding {v!r} "
                                     f"(use ${', $'.join(FIELDS)})")
            skills.append(Skill(e["skill"], tuple((str(k), v) for k, v in params.items())))
        out[op] = tuple(skills)
    missing = [op for op in OPS if op not in out]
    if missing:
        raise InputError(f"{where}: skills: no entry for {', '.join(missing)} (every op needs its skills)")
    return SkillLibrary(source=where, skills=out)
