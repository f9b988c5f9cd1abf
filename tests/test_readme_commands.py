"""Every `cosim` command of the README's ```sh blocks, and of the docs/ pages its usage, results and
internals moved to (PAGES), runs as written (issue 34, item 14): exit 0, no traceback, in reading
order (an export before the run of the package it wrote), in a scratch folder holding copies of
scenarios/, fmus/ and Modelica/ (the commands write there: force-spline into scenarios/compressor/splines,
build-fmus into fmus/), never in the checkout.

Not run, each with its reason in SKIPPED: `cosim reproduce` (every scenario and study, minutes; the
helpers of this project never run it, and each study's command is run here), and a sweep on a Dask
cluster (`--scheduler`: it needs a scheduler at that address). The install lines (venv, pip) are not
`cosim` commands. Heavy ones (the studies, calibrate: 10-30 s each on 2 cores) run as written too."""

from __future__ import annotations

import re
import shlex
import shutil
from pathlib import Path

import pytest

from conftest import ROOT, run_cli

#: why a README command is not run here
SKIPPED = {"reproduce": "cosim reproduce runs every scenario and study (minutes); each study's own command is run here",
           "--scheduler": "a sweep on a Dask cluster needs a scheduler at the given address"}


def readme_commands(text: str) -> list[str]:
    """The `cosim ...` lines of the ```sh blocks, their trailing `# comments` removed."""
    commands, inside = [], False
    for line in text.splitlines():
        if line.startswith("```"):
            inside = line.strip() in ("```sh", "```bash", "```shell") if not inside else False
            continue
        if inside and line.startswith("cosim "):
            commands.append(re.sub(r"\s+#.*$", "", line).strip())
    return commands


#: the README and the pages its usage, results and internals moved to (issue 36, item 4), in reading order
PAGES = ("README.md", "docs/usage.md", "docs/results.md", "docs/internals.md")
COMMANDS = [c for page in PAGES for c in readme_commands((ROOT / page).read_text(encoding="utf-8"))]


def test_the_readme_has_commands_and_no_placeholders():
    assert readme_commands((ROOT / "README.md").read_text(encoding="utf-8"))  # its first run, at least
    assert len(COMMANDS) >= 15
    for command in COMMANDS:  # as written: no FILE, SYSTEM.ssp or [--optional] to fill in
        assert not re.search(r"\bFILE\b|SYSTEM\.|\[--|\|", command), command


@pytest.fixture(scope="module")
def scratch(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("readme")
    for name in ("scenarios", "fmus", "Modelica"):
        shutil.copytree(ROOT / name, folder / name)
    return folder


def _skip(command: str) -> str | None:
    words = shlex.split(command)
    return next((why for key, why in SKIPPED.items() if words[1] == key or key in words), None)


def _id(index: int, command: str) -> str:
    """A readable test id: the subcommand and its first argument's name (`study-compressor`)."""
    words = shlex.split(command)[1:]
    target = Path(words[1]).stem if len(words) > 1 and not words[1].startswith("-") else ""
    return f"{index:02d}-{words[0]}" + (f"-{target}" if target else "")


@pytest.mark.parametrize("command", COMMANDS, ids=[_id(i, c) for i, c in enumerate(COMMANDS)])
def test_a_readme_command_runs_as_written(command, scratch):
    why = _skip(command)
    if why:
        pytest.skip(why)
    done = run_cli(*shlex.split(command)[1:], cwd=scratch)
    assert done.returncode == 0, f"{command}: exit {done.returncode}\n{done.stderr}"
    assert "Traceback" not in done.stderr and "internal error" not in done.stderr, done.stderr
    if command.startswith("cosim force-spline"):  # the committed splines are what the command writes
        for committed in sorted((ROOT / "scenarios/compressor/splines").glob("*.csv")):
            written = scratch / "scenarios/compressor/splines" / committed.name
            assert written.read_text() == committed.read_text(), committed.name
