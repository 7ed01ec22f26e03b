"""The results of a batch: results.jsonl, results.csv, the summary and summary.html.

Rows are sorted by (job, target), so two batches over the same dataset with the same
seed give the same files whatever the engine or worker count, except for the
``time`` fields.
"""

from __future__ import annotations

import csv
import io
import json
import statistics
from collections import Counter
from pathlib import Path
from typing import Any

from maintplan_cli.pipeline.stages import CHAIN

COUNT_COLUMNS = ("components", "connections", "primitives", "blocked", "cost")


def sorted_rows(results: list[dict[str, Any]]) -> list[dict[str, Any]]:
    rows = [r for res in results for r in res["rows"]]
    return sorted(rows, key=lambda r: (r["job"], r["target"]))


def csv_text(rows: list[dict[str, Any]], stages: list[str]) -> str:
    """One line per row: identity, outcome, per-stage status/exit/time, the counts."""
    order = [s.name for s in CHAIN if s.name in stages]
    head = ["job", "assembly", "target", "seed", "status", "failed_stage", "exit_code", "reason", "time"]
    for s in order:
        head += [f"{s}_status", f"{s}_exit_code", f"{s}_time"]
    head += list(COUNT_COLUMNS)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(head)
    for r in rows:
        line = [r["job"], r["assembly"], r["target"], r["seed"], r["status"], r["failed_stage"] or "", r["exit_code"],
                r["reason"], f"{r['time']:.4f}"]
        for s in order:
            st = r["stages"].get(s, {})
            t = st.get("time")
            line += [st.get("status", ""), "" if st.get("exit_code") is None else st["exit_code"],
                     "" if t is None else f"{t:.4f}"]
        line += ["" if r["counts"].get(c) is None else r["counts"][c] for c in COUNT_COLUMNS]
        w.writerow(line)
    return buf.getvalue()


def summarise(rows: list[dict[str, Any]], stages: list[str], skipped: list[tuple[str, str]], wall: float) -> dict:
    """Success rate per stage, time distribution and the most common failure reasons."""
    per_stage = {}
    for s in [st.name for st in CHAIN if st.name in stages]:
        ran = [r["stages"][s] for r in rows if s in r["stages"] and r["stages"][s]["status"] in ("ok", "failed",
                                                                                                "crashed")]
        ok = sum(1 for x in ran if x["status"] == "ok")
        per_stage[s] = {"attempted": len(ran), "ok": ok, "rate": ok / len(ran) if ran else None}
    times = sorted(r["time"] for r in rows)
    reasons = Counter(r["reason"] for r in rows if r["status"] != "ok")
    jobs = {r["job"] for r in rows}

    def q(p: float) -> float | None:
        return times[min(len(times) - 1, int(p * len(times)))] if times else None

    return {
        "jobs": len(jobs), "rows": len(rows), "ok": sum(1 for r in rows if r["status"] == "ok"),
        "failed": sum(1 for r in rows if r["status"] != "ok"), "stages": per_stage,
        "time": {"wall": wall, "median": statistics.median(times) if times else None, "p90": q(0.9),
                 "max": times[-1] if times else None, "total": sum(times)},
        "failure_reasons": [{"reason": k, "count": v} for k, v in reasons.most_common(5)],
        "skipped_folders": [{"folder": f, "reason": why} for f, why in skipped],
    }


def summary_table(summary: dict[str, Any]):
    """A rich renderable of the summary (printed on stderr by the command)."""
    from rich.console import Group
    from rich.table import Table

    t = Table(title=f"batch: {summary['jobs']} jobs, {summary['rows']} rows, {summary['ok']} ok, "
                    f"{summary['failed']} failed ({summary['time']['wall']:.1f} s)")
    t.add_column("stage")
    t.add_column("attempted", justify="right")
    t.add_column("ok", justify="right")
    t.add_column("success", justify="right")
    for s, v in summary["stages"].items():
        t.add_row(s, str(v["attempted"]), str(v["ok"]), "-" if v["rate"] is None else f"{100 * v['rate']:.1f} %")
    parts: list[Any] = [t]
    if summary["failure_reasons"]:
        f = Table(title="most common failure reasons")
        f.add_column("count", justify="right")
        f.add_column("reason", overflow="fold")
        for x in summary["failure_reasons"]:
            f.add_row(str(x["count"]), x["reason"])
        parts.append(f)
    if summary["skipped_folders"]:
        k = Table(title="skipped folders")
        k.add_column("folder")
        k.add_column("why")
        for x in summary["skipped_folders"]:
            k.add_row(x["folder"], x["reason"])
        parts.append(k)
    return Group(*parts)


def summary_html(summary: dict[str, Any], rows: list[dict[str, Any]]) -> str:
    """summary.html: the tables and two plots (job-time histogram, success rate per stage)."""
    from maintplan_cli.pipeline import report_figures as figs
    from maintplan_cli.pipeline.report import CSS, esc, img, table

    st = summary["stages"]
    stage_rows = [[s, v["attempted"], v["ok"], None if v["rate"] is None else round(100 * v["rate"], 1)]
                  for s, v in st.items()]
    body = [
        f"<h1>maintplan batch</h1><p class=\"sub\">{summary['jobs']} jobs, {summary['rows']} rows: "
        f"{summary['ok']} ok, {summary['failed']} failed; wall time {summary['time']['wall']:.2f} s</p>",
        '<section id="stages"><h2>Success per stage</h2>',
        table(["stage", "attempted", "ok", "success (%)"], stage_rows, {1, 2, 3}),
        img(figs.bars(list(st), [100 * (v["rate"] or 0) for v in st.values()], "success (%)", "success per stage"),
            "success per stage"),
        '</section><section id="times"><h2>Time per row</h2>',
        table(["median (s)", "p90 (s)", "max (s)", "sum (s)"],
              [[summary["time"][k] for k in ("median", "p90", "max", "total")]], {0, 1, 2, 3}),
        img(figs.histogram([r["time"] for r in rows], "time per row (s)", "time distribution"), "time histogram"),
        '</section><section id="failures"><h2>Most common failure reasons</h2>',
        table(["count", "reason"], [[x["count"], x["reason"]] for x in summary["failure_reasons"]], {0}),
        '</section><section id="skipped"><h2>Skipped folders</h2>',
        table(["folder", "why"], [[x["folder"], x["reason"]] for x in summary["skipped_folders"]]),
        "</section>",
    ]
    return (f'<!DOCTYPE html><html lang="en"><head><meta charset="utf-8"><title>maintplan batch</title>'
            f"<style>{CSS}</style></head><body>{''.join(body)}<p>{esc(len(rows))} rows in results.csv / "
            "results.jsonl</p></body></html>\n")


def write_results(out: Path, results: list[dict[str, Any]], stages: list[str], skipped: list[tuple[str, str]],
                  wall: float, *, html: bool = True) -> dict[str, Any]:
    from maintplan_cli.artifacts.io import atomic_write_text

    rows = sorted_rows(results)
    atomic_write_text(out / "results.jsonl", "".join(json.dumps(r, sort_keys=True) + "\n" for r in rows))
    atomic_write_text(out / "results.csv", csv_text(rows, stages))
    summary = summarise(rows, stages, skipped, wall)
    atomic_write_text(out / "summary.json", json.dumps(summary, indent=2, sort_keys=True) + "\n")
    if html:
        atomic_write_text(out / "summary.html", summary_html(summary, rows))
    return summary


def load_rows(path: Path) -> list[dict[str, Any]]:
    return [json.loads(ln) for ln in path.read_text(encoding="utf-8").splitlines() if ln.strip()]
