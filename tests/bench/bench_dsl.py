"""compile-dsl figures (issue 9): parse + validate >= 1,000 statements/s; a 30-statement
program checked <= 50 ms after start-up; 1 MB of garbage rejected in bounded time.

Run alone: ``python -m tests.bench.run dsl``. Medians over several runs; the machine is
shared, so CPU time (``process_time``, what this process used) is reported beside wall
time. Peers measured in the same run: ANTLR's generated lexer instead of the regex
token source, and LL prediction with recovery instead of SLL with bail-out.
"""

from __future__ import annotations

import random
import statistics
import tempfile
import time
from pathlib import Path

RATE_TARGET = 1000.0  # statements / s
CHECK_TARGET_MS = 50.0


def _timed(fn, runs: int) -> tuple[float, float]:
    """Median (wall, cpu) seconds of ``runs`` calls."""
    wall, cpu = [], []
    for _ in range(runs):
        w, c = time.perf_counter(), time.process_time()
        fn()
        cpu.append(time.process_time() - c)
        wall.append(time.perf_counter() - w)
    return statistics.median(wall), statistics.median(cpu)


def synthetic_program(n_steps: int) -> tuple[str, int]:
    """A program of ``n_steps`` (move + pull) pairs inside a guard; returns (text, statements)."""
    lines = ["// synthetic benchmark program", "program bench;", "units m, N, Nm, rad;", "", "tool gr.2f;", "tool sd.M4;", ""]
    for i in range(n_steps):
        lines.append(f"pose c{i}.approach = [{0.001 * i:.3f}, 0.2, 0.05];")
        lines.append(f"pose c{i}.target = [{0.001 * i:.3f}, 0.2, 0.12];")
    lines.append("")
    for i in range(n_steps):
        lines.append(f"// step {i + 1}")
        lines.append(f"move to c{i}.approach;")
        op, tool, pre = ("twist", "sd.M4", "rot") if i % 3 == 0 else ("pull", "gr.2f", "fits")
        post = "fits" if op == "twist" else "free"
        extra = "torque 0.8 rotate 12.566" if op == "twist" else "force 10"
        lines.append(f"{op} c{i} with {tool} from c{i}.approach to c{i}.target along [0, 0, 1] {extra} : "
                     f"{pre}(c{i}) -> {post}(c{i});")
    return "\n".join(lines) + "\n", 2 * n_steps


def bench_rate(n_steps: int, runs: int) -> dict:
    from maintplan_cli.dsl.checker import check_program
    from maintplan_cli.dsl.parse import parse_program

    text, n = synthetic_program(n_steps)
    assert check_program(text, load_files=False).ok
    rows = {}
    for name, fn in (
        ("parse + validate (regex tokens, SLL)", lambda: check_program(text, load_files=False)),
        ("parse only, AST (regex tokens, SLL)", lambda: parse_program(text)),
        ("peer: parse, ANTLR lexer, SLL", lambda: parse_program(text, lexer="antlr")),
        ("peer: parse, ANTLR lexer, LL only", lambda: parse_program(text, lexer="antlr", sll=False)),
    ):
        wall, cpu = _timed(fn, runs)
        rows[name] = {"statements": n, "wall_s": wall, "cpu_s": cpu, "rate_wall": n / wall, "rate_cpu": n / cpu}
    return rows


def bench_check_30(runs: int) -> dict:
    """The valve-sized case: 30 statements checked against real artifacts on disk."""
    from maintplan_cli.dsl.checker import check_program
    from tests.dsl.fixtures import write_valve

    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        files = write_valve(folder)
        from maintplan_cli.dsl.service import compile_command

        out = folder / "program.mpl"
        compile_command(files["sequence"], out, paths=files["paths"])
        base, n_extra = out.read_text(), 0
        # pad to exactly 30 statements with extra moves inside the guard (16 compiled + 14)
        extra = "".join("    move to valve.pull.target;\n" for _ in range(14))
        text = base.replace("} else {", extra + "} else {", 1)
        from maintplan_cli.dsl.service import count_statements

        res = check_program(text, base_dir=folder)
        assert res.ok, res.issues
        n_extra = count_statements(res.program)
        wall, cpu = _timed(lambda: check_program(text, base_dir=folder), runs)
        prog = folder / "p30.mpl"
        prog.write_text(text)
        fresh = _fresh_process(prog, 3)
    return {"statements": n_extra, "median_wall_ms": wall * 1e3, "median_cpu_ms": cpu * 1e3, **fresh}


_FRESH = """
import sys, time
t0 = time.perf_counter()
from maintplan_cli.dsl.checker import check_file
from maintplan_cli.dsl.context import preload
from maintplan_cli.dsl.parse import warm_up
preload()
if sys.argv[2] == "warm":
    warm_up()
t1, c1 = time.perf_counter(), time.process_time()
r = check_file(sys.argv[1])
t2, c2 = time.perf_counter(), time.process_time()
assert r.ok
print(t1 - t0, t2 - t1, c2 - c1)
"""


def _fresh_process(prog: Path, runs: int) -> dict:
    """A new interpreter per run: start-up (imports of the parser and the artifact models),
    then the first check (parse, read and validate the six artifacts, all checks)."""
    import subprocess
    import sys

    imports, firsts, firsts_cpu, cold, cmd = [], [], [], [], []
    for _ in range(runs):
        out = subprocess.run([sys.executable, "-c", _FRESH, str(prog), "warm"], capture_output=True, text=True,
                             check=True)
        a, b, c = (float(x) for x in out.stdout.split())
        imports.append(a)
        firsts.append(b)
        firsts_cpu.append(c)
        out = subprocess.run([sys.executable, "-c", _FRESH, str(prog), "cold"], capture_output=True, text=True,
                             check=True)
        cold.append(float(out.stdout.split()[1]))
        w = time.perf_counter()
        subprocess.run([sys.executable, "-m", "maintplan_cli", "compile-dsl", "--check", str(prog), "-q"], check=True,
                       capture_output=True)
        cmd.append(time.perf_counter() - w)
    return {"fresh_import_ms": statistics.median(imports) * 1e3, "fresh_first_check_ms": statistics.median(firsts) * 1e3,
            "fresh_first_check_cpu_ms": statistics.median(firsts_cpu) * 1e3,
            "fresh_first_check_no_warmup_ms": statistics.median(cold) * 1e3,
            "command_total_ms": statistics.median(cmd) * 1e3}


def bench_garbage(runs: int) -> dict:
    from maintplan_cli.dsl.checker import check_program

    rng = random.Random(0)
    garbage = "".join(rng.choice("{}[]();:,.=<>-\"/*abc 019\n") for _ in range(1 << 20))
    words = "".join(rng.choice("abcdefgh \n") for _ in range(1 << 20))
    rows = {}
    for name, text in (("1 MB random punctuation", garbage), ("1 MB of words after a header", "program x;\n" + words)):
        res = check_program(text, load_files=False)
        wall, cpu = _timed(lambda t=text: check_program(t, load_files=False), runs)
        rows[name] = {"wall_s": wall, "cpu_s": cpu, "issues": len(res.issues)}
    return rows


def run(quick: bool = False) -> dict:
    runs = 3 if quick else 5
    rate = bench_rate(250 if quick else 500, runs)
    chk = bench_check_30(10 if quick else 30)
    garbage = bench_garbage(2 if quick else 3)

    print(f"{'case':44s} {'stmts':>6s} {'wall s':>8s} {'cpu s':>8s} {'stmt/s wall':>12s} {'stmt/s cpu':>11s}")
    for name, r in rate.items():
        print(f"{name:44s} {r['statements']:6d} {r['wall_s']:8.3f} {r['cpu_s']:8.3f} {r['rate_wall']:12.0f} "
              f"{r['rate_cpu']:11.0f}")
    main = rate["parse + validate (regex tokens, SLL)"]
    print(f"target >= {RATE_TARGET:.0f} stmt/s: {'met' if main['rate_cpu'] >= RATE_TARGET else 'NOT met'} (cpu), "
          f"{'met' if main['rate_wall'] >= RATE_TARGET else 'not met'} (wall)")
    peer = rate["peer: parse, ANTLR lexer, LL only"]
    print(f"speed-up of the chosen path over ANTLR lexer + LL: {peer['cpu_s'] / rate['parse only, AST (regex tokens, SLL)']['cpu_s']:.2f}x (cpu)")
    print(f"\n30-statement valve program checked against its artifacts ({chk['statements']} statements):")
    print(f"  fresh process: start-up (imports, parser warm-up) {chk['fresh_import_ms']:.0f} ms, then first check "
          f"{chk['fresh_first_check_ms']:.1f} ms wall / {chk['fresh_first_check_cpu_ms']:.1f} ms cpu (target <= "
          f"{CHECK_TARGET_MS:.0f} ms: {'met' if chk['fresh_first_check_cpu_ms'] <= CHECK_TARGET_MS else 'NOT met'} "
          f"(cpu), {'met' if chk['fresh_first_check_ms'] <= CHECK_TARGET_MS else 'not met'} (wall)); whole command "
          f"`maintplan compile-dsl --check` {chk['command_total_ms']:.0f} ms")
    print(f"  fresh process without the parser warm-up: first check {chk['fresh_first_check_no_warmup_ms']:.1f} ms")
    print(f"  warm, in process: median {chk['median_wall_ms']:.1f} ms wall / {chk['median_cpu_ms']:.1f} ms cpu")
    print()
    for name, r in garbage.items():
        print(f"garbage: {name:32s} rejected in {r['wall_s']:.2f} s wall / {r['cpu_s']:.2f} s cpu with {r['issues']} issues")
    return {"rate": rate, "check_30": chk, "garbage": garbage}


if __name__ == "__main__":
    run()
