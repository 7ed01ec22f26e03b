"""The lazy command group: each command's module loads only when the command runs."""

from __future__ import annotations

import io
import subprocess
import sys

import pytest
from rich.console import Console
from typer.testing import CliRunner

from maintplan_cli.cli import main as cli_main
from maintplan_cli.cli.common import plain


def _modules_after(argv: list[str]) -> set[str]:
    code = (
        "import sys\n"
        "from maintplan_cli.cli.main import app\n"
        f"try:\n    app({argv!r}, standalone_mode=False)\n"
        "except BaseException:\n    pass\n"
        "print('\\n'.join(sorted(sys.modules)))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    return set(out.split())


def test_every_command_module_registers_its_name():
    for name in cli_main.COMMANDS:
        cmd = cli_main.load_command(name)
        assert cmd is not None and cmd.name == name
    assert cli_main.load_command("no-such") is None


def test_help_lists_every_command_in_pipeline_order():
    r = CliRunner().invoke(cli_main.app, ["--help"])
    assert r.exit_code == 0
    pos = [r.output.find(f" {name} ") for name in cli_main.COMMANDS]
    assert all(p > 0 for p in pos) and pos == sorted(pos)


def test_version_imports_no_command_and_no_heavy_library():
    mods = _modules_after(["--version"])
    assert not any(m.startswith("maintplan_cli.cli.") and m not in ("maintplan_cli.cli.main",) for m in mods
                   if m != "maintplan_cli.cli.common"), sorted(m for m in mods if m.startswith("maintplan_cli.cli."))
    for heavy in ("numpy", "numba", "rich", "pydantic", "scipy"):
        assert heavy not in mods


def test_a_command_imports_only_its_own_module():
    mods = _modules_after(["schema", "--list"])
    cli_mods = {m for m in mods if m.startswith("maintplan_cli.cli.")}
    assert cli_mods == {"maintplan_cli.cli.main", "maintplan_cli.cli.common", "maintplan_cli.cli.schema"}
    assert "numba" not in mods and "rich" not in mods


@pytest.mark.parametrize("markup", [
    "[green]sequence[/] 10 steps, cost 2.5 -> out.json",
    "[yellow]warning:[/] pose [0.1, 0.2, 0.3] is far",
    r"a \[bold] literal, \\[red]tag[/red] after a backslash",
    "[bold red]x[/] [#ff0000]y[/] [1] [link=https://x.org]c[/link] [italic]open",
])
def test_plain_matches_what_rich_prints_without_colour(markup):
    c = Console(file=io.StringIO(), highlight=False, soft_wrap=True, emoji=False)
    c.print(markup)
    assert plain(markup) == c.file.getvalue().rstrip("\n")


@pytest.mark.parametrize("text", ["pose [0.1, 0.2]", "[red]not a tag[/]", "a \\[b] c", "x\\\\[bold]y",
                                  "[link=https://x]z[/link] [@click] [#fff]"])
def test_escape_matches_rich_and_plain_undoes_it(text):
    from rich.markup import escape as rich_escape

    from maintplan_cli.cli.common import escape

    assert escape(text) == rich_escape(text)
    c = Console(file=io.StringIO(), highlight=False, soft_wrap=True, emoji=False)
    c.print(escape(text))
    assert plain(escape(text)) == c.file.getvalue().rstrip("\n") == text
