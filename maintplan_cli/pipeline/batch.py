"""``maintplan batch``: the chosen stages for every assembly of a dataset, one row per (assembly, target).

A *job* is one assembly: its assembly-level stages (relgraph, and voxelize/asd when a
scene is given) run once, then the target stages (mp-plan, simulate, fuse, sequence,
pathplan, compile-dsl) for each target. Stages are their runners called in-process with
the request the job's options give (:func:`maintplan_cli.pipeline.run.execute`), so a
row's exit codes and reasons are the stage's own. Each job's seed is derived from ``--seed`` and the job's name, and rows
are sorted by (job, target): the rows do not depend on worker count, engine or order,
only their ``time`` fields do. A job's result is saved in ``jobs/<name>/result.json``
as soon as it finishes, keyed by the hash of its inputs and parameters; ``--resume``
reuses every result whose key still matches.
"""

from __future__ import annotations

import hashlib
import json
import shlex
import time
from pathlib import Path
from typing import Any

from maintplan_cli import __version__
from maintplan_cli.artifacts.io import atomic_write_text
from maintplan_cli.artifacts.runconfig import RunConfigData
from maintplan_cli.errors import InputError
from maintplan_cli.pipeline.cache import Hasher
from maintplan_cli.pipeline.run import command_line, counts_of, execute
from maintplan_cli.pipeline.stages import CHAIN, STAGE_BY_NAME, RunContext, enabled_stages, stage_request

ASSEMBLY_LEVEL = ("relgraph", "voxelize", "asd")
RESULT = "result.json"


def job_seed(seed: int, name: str) -> int:
    """A job's seed: the first 31 bits of sha256("<seed>:<name>") (independent of order and engine)."""
    return int(hashlib.sha256(f"{seed}:{name}".encode()).hexdigest()[:8], 16) & 0x7FFFFFFF


def safe_name(s: str) -> str:
    return "".join(ch if ch.isalnum() or ch in "-_." else "_" for ch in s) or "_"


class _JobContext(RunContext):
    """Outputs of assembly-level stages in the job folder, target stages in ``t/<target>/``."""

    target_dir: Path

    def out(self, stage: str) -> Path:
        base = self.outdir if stage in ASSEMBLY_LEVEL else self.target_dir
        return base / STAGE_BY_NAME[stage].output


def make_tasks(entries: list[Any], stages: list[str], seed: int, results: Path) -> list[dict[str, Any]]:
    """One plain-dict task per assembly (picklable for process pools and Dask)."""
    hasher = Hasher()
    return [make_task(e, stages, seed, results, hasher) for e in entries]


def make_task(e: Any, stages: list[str], seed: int, results: Path, hasher: Hasher | None = None) -> dict[str, Any]:
    """The task of one dataset entry; ``key`` hashes its inputs, parameters and maintplan's version."""
    hasher = hasher or Hasher()
    folder = e.path if e.kind == "meshes" else e.path.parent
    content = hasher.path(folder) + ("" if e.kind == "meshes" else hasher.path(e.path))
    scene = str(e.scene) if e.scene else None
    scene_hash = hasher.path(Path(scene).parent) if scene else None
    task = {
        "name": e.name, "assembly": str(e.path), "kind": e.kind, "unit": e.unit, "targets": list(e.targets),
        "stages": list(stages), "options": e.options, "scene": scene, "seed": job_seed(seed, e.name),
        "workdir": str(results / "jobs" / safe_name(e.name)),
    }
    ident = {k: v for k, v in task.items() if k not in ("workdir", "assembly")}
    ident.update(content=content, scene_hash=scene_hash, version=__version__)
    task["key"] = hashlib.sha256(json.dumps(ident, sort_keys=True, default=str).encode()).hexdigest()
    return task


def _data(task: dict[str, Any], target: str) -> RunConfigData:
    stages = {}
    for name, opts in (task["options"] or {}).items():
        if name in STAGE_BY_NAME:
            stages[name] = {"options": opts}
    if task["kind"] == "meshes" and task["unit"] and "unit" not in stages.get("relgraph", {}).get("options", {}):
        stages.setdefault("relgraph", {"options": {}})["options"]["unit"] = task["unit"]
    return RunConfigData(assembly=task["assembly"], target=target, scene=task["scene"], seed=task["seed"],
                         stages=stages)


def _read_json(path: Path) -> Any:
    try:
        with open(path, encoding="utf-8") as fh:
            return json.load(fh)
    except (OSError, ValueError):
        return None


def _counts(ctx: _JobContext, target: str, summaries: dict[str, dict[str, Any]]) -> dict[str, Any]:
    """Counts of a row: components, connections, primitives and blocked parts (removed besides the target).

    From the stages' --json summaries when they have them (re-reading a 350 kB relation
    graph only to count it was a tenth of a small job), else from the artifacts.
    """
    out: dict[str, Any] = {}
    s = summaries.get("relgraph", {})
    if isinstance(s.get("components"), dict) and isinstance(s.get("connections"), int):
        out["components"] = len(s["components"])
        out["connections"] = s["connections"]
    else:
        rg = _read_json(ctx.out("relgraph")) if "relgraph" in ctx.enabled else None
        if isinstance(rg, dict):
            out["components"] = len(rg["data"]["components"])
            out["connections"] = len(rg["data"]["connections"])
    s = summaries.get("mp-plan", {})
    if isinstance(s.get("primitives"), list) and isinstance(s.get("moved"), list):
        out["primitives"] = len(s["primitives"])
        out["blocked"] = len(set(s["moved"]) - {target})
    else:
        mp = _read_json(ctx.out("mp-plan")) if "mp-plan" in ctx.enabled else None
        if isinstance(mp, dict):
            prims = mp["data"]["primitives"]
            out["primitives"] = len(prims)
            out["blocked"] = len({p["component"] for p in prims} - {target})
    seq = _read_json(ctx.out("sequence")) if "sequence" in ctx.enabled else None
    if isinstance(seq, dict):
        out["cost"] = seq["data"]["cost"]
    return out


def _run_stage(ctx: _JobContext, name: str) -> dict[str, Any]:
    out = ctx.out(name)
    out.parent.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    try:
        request = stage_request(ctx, name)
    except InputError as exc:  # an option the stage does not have: the config's fault, exit 1
        return {"status": "failed", "exit_code": 1, "reason": f"{name}: {exc}", "time": 0.0}
    done = execute(name, request)
    code = done.code
    res: dict[str, Any] = {"status": "ok", "exit_code": code, "time": time.perf_counter() - t0}
    if code == 0 and not out.exists():
        code, done.message = 1, f"error: {name} wrote no {out.name}"
        done.log += "\n" + done.message
    if code != 0:
        res["status"] = "crashed" if code < 0 else "failed"
        res["exit_code"] = 1 if code < 0 else code
        reason = (done.message if code > 0 else "crashed: " + (done.message or "?")).strip()
        # paths inside the results folder are written relative to it, so rows compare across result folders
        res["reason"] = reason.replace(str(ctx.outdir.parent.parent) + "/", "")
        argv = " ".join(shlex.quote(t) for t in command_line(name, request))
        (out.parent / f"{name}.log").write_text(f"$ maintplan {argv}\n{done.log}\n", encoding="utf-8")
    else:
        res["counts"] = {k: v for k, v in counts_of(done.summary).items() if k != "output"}
        res["_summary"] = done.summary
    return res


def run_task(task: dict[str, Any]) -> dict[str, Any]:
    """Run one job in this process; returns ``{"name", "key", "rows"}`` and saves it in the job folder."""
    workdir = Path(task["workdir"])
    workdir.mkdir(parents=True, exist_ok=True)
    shared: dict[str, dict[str, Any]] = {}
    rows = []
    for target in task["targets"]:
        data = _data(task, target)
        ctx = _JobContext(config_file=workdir / "batch.yaml", data=data, outdir=workdir)
        ctx.target_dir = workdir / "t" / safe_name(target)
        ctx.enabled = enabled_stages(data) & set(task["stages"])
        row: dict[str, Any] = {"job": task["name"], "assembly": task["name"], "target": target, "seed": task["seed"],
                               "status": "ok", "failed_stage": None, "exit_code": 0, "reason": "", "stages": {}}
        summaries: dict[str, dict[str, Any]] = {}
        for st in CHAIN:
            if st.name not in task["stages"]:
                continue
            if st.name not in ctx.enabled:
                row["stages"][st.name] = {"status": "skipped", "exit_code": None, "time": 0.0,
                                          "reason": "not available for this job (scene or upstream stage missing)"}
                continue
            if row["status"] != "ok":
                row["stages"][st.name] = {"status": "skipped", "exit_code": None, "time": 0.0}
                continue
            if st.name in ASSEMBLY_LEVEL:
                res = shared.get(st.name) or _run_stage(ctx, st.name)
                shared[st.name] = res
            elif target == "-":
                res = {"status": "failed", "exit_code": 1, "time": 0.0, "reason": "no components to target"}
            else:
                res = _run_stage(ctx, st.name)
            row["stages"][st.name] = {k: v for k, v in res.items() if k not in ("reason", "_summary")}
            summaries[st.name] = res.get("_summary") or {}
            if res["status"] != "ok":
                row.update(status="failed", failed_stage=st.name, exit_code=res["exit_code"], reason=res["reason"])
        row["counts"] = _counts(ctx, target, summaries)
        row["time"] = sum(st.get("time") or 0.0 for st in row["stages"].values())
        rows.append(row)
    result = {"name": task["name"], "key": task["key"], "rows": rows}
    atomic_write_text(workdir / RESULT, json.dumps(result, sort_keys=True) + "\n")
    return result


def failed_result(task: dict[str, Any], reason: str, exit_code: int = 1) -> dict[str, Any]:
    """Rows for a job that never returned (timeout, crash of the worker process)."""
    rows = [{"job": task["name"], "assembly": task["name"], "target": t, "seed": task["seed"], "status": "failed",
             "failed_stage": "job", "exit_code": exit_code, "reason": reason, "stages": {}, "counts": {}, "time": 0.0}
            for t in task["targets"]]
    return {"name": task["name"], "key": task["key"], "rows": rows}


def previous_result(task: dict[str, Any]) -> dict[str, Any] | None:
    """The saved result of a job when its key still matches (for --resume)."""
    doc = _read_json(Path(task["workdir"]) / RESULT)
    if isinstance(doc, dict) and doc.get("key") == task["key"] and isinstance(doc.get("rows"), list):
        return doc
    return None


def worker_version() -> str:
    """What a worker reports before it gets jobs (Dask refuses a worker whose version differs)."""
    return __version__


RESULT_FILES = ("results.jsonl", "results.csv", "summary.json", "summary.html")


def claim_results(output: Path, *, resume: bool, force: bool, partial: bool = False) -> None:
    """A results folder that holds another batch's results is refused (InputError, exit 1)
    unless ``resume`` (reuse its jobs) or ``force`` (replace them: its result files and job
    folders are removed first, so no job of the earlier batch stays beside the new ones).
    ``partial``: a ``--job`` run adds job results to a shared folder (the --print-commands way)."""
    import shutil

    out = Path(output)
    if out.exists() and not out.is_dir():
        raise InputError(f"-o {out}: is a file (give a folder for the results)")
    held = [n for n in RESULT_FILES if (out / n).exists()] + (["jobs/"] if (out / "jobs").is_dir() else [])
    if not held or resume or partial:
        return
    if not force:
        raise InputError(f"-o {out}: holds the results of another batch ({', '.join(held)}); give --resume to "
                         "reuse its unchanged jobs, --force to replace them, or another folder")
    for n in RESULT_FILES:
        (out / n).unlink(missing_ok=True)
    shutil.rmtree(out / "jobs", ignore_errors=True)
