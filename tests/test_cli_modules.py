"""The command line's layout: every command group registers its subcommands with their
options, the group modules import only lower layers, and the version has one home."""

from __future__ import annotations

import ast
import os
import re
import subprocess
import sys

import pytest

import urdfkit
from conftest import ROOT
from urdfkit.cli import main

# The command line as documented, written out by hand: each subcommand's usage options and
# positional metavars (argparse's usage line shows the first spelling of each option), then
# the long spellings its options list must show too.  A group module that forgets to
# register a command, or drops or adds an option, changes one of these.
USAGE = {
    "check": {"-h", "--package", "--strict", "--meshes", "-q", "FILE"},
    "info": {"-h", "--package", "--json", "FILE", "NAME:=VALUE"},
    "tree": {"-h", "--package", "--dot", "-o", "--strict", "FILE", "NAME:=VALUE"},
    "fk": {"-h", "--package", "--q", "--q-name", "--link", "--format", "--json", "FILE",
           "NAME:=VALUE"},
    "ik": {"-h", "--package", "--link", "--xyz", "--rpy", "--quat", "--base", "--q0", "--tol",
           "--seed", "--all-solutions", "--json", "FILE", "NAME:=VALUE"},
    "xacro": {"-h", "--package", "-o", "FILE", "NAME:=VALUE"},
    "plot": {"-h", "--package", "--q", "--q-name", "-o", "--geometry", "--no-frames", "--view",
             "--elev", "--azim", "--dpi", "--title", "FILE", "NAME:=VALUE"},
    "dh": {"-h", "--package", "--ets", "--let", "--base", "--tip", "--convention", "--format",
           "--snap", "--tol", "--mimic", "FILE", "NAME:=VALUE"},
    "dh2urdf": {"-h", "-o", "--name", "--no-visuals", "TABLE.json"},
    "attach": {"-h", "--package", "-o", "--at", "--xyz", "--rpy", "--prefix", "--joint-name",
               "FILE", "NAME:=VALUE"},
    "reroot": {"-h", "--package", "-o", "--keep-axes", "FILE", "NAME:=VALUE"},
    "merge-fixed": {"-h", "--package", "-o", "--keep", "FILE", "NAME:=VALUE"},
    "prefix": {"-h", "--package", "-o", "FILE", "NAME:=VALUE"},
    "rename": {"-h", "--package", "-o", "--kind", "FILE", "NAME:=VALUE"},
    "scale": {"-h", "--package", "-o", "--masses", "FILE", "NAME:=VALUE"},
    "diff": {"-h", "--package", "--tol", "--seed", "-n", "--kinematic", "--json",
             "NAME:=VALUE"},
    "mjcf": {"-h", "--package", "-o", "--meshdir", "--no-copy", "--actuators", "--kp",
             "--floating-base", "--inertia", "--geometry", "--verify", "FILE", "NAME:=VALUE"},
    "view": {"-h", "--package", "--q", "--q-name", "--host", "--port", "--watch",
             "--collision", "--link", "--export", "FILE", "NAME:=VALUE"},
}
# Every command that reads a URDF or xacro file limits xacro expansion the same way.
for _command in ("check", "info", "tree", "fk", "ik", "xacro", "plot", "dh", "mjcf", "view"):
    USAGE[_command] |= {"--xacro-timeout", "--xacro-memory"}
LONG = {"check": {"--help", "--quiet"}, "tree": {"--output"}, "xacro": {"--output"},
        "plot": {"--output"}, "dh2urdf": {"--output"}, "attach": {"--output"},
        "reroot": {"--output"}, "merge-fixed": {"--output"}, "prefix": {"--output"},
        "rename": {"--output"}, "scale": {"--output"}, "diff": {"--configurations"},
        "mjcf": {"--output"}}

_OPTION = re.compile(r"(?<![\w-])-{1,2}[A-Za-z][\w-]*")
_METAVAR = re.compile(r"\b(?:FILE|NAME:=VALUE|TABLE\.json)(?=[\s\].]|$)")


def _usage_words(text: str) -> set[str]:
    """Option spellings and positional metavars of the usage block (up to the first blank
    line, however argparse wraps it)."""
    usage = text.split("\n\n", 1)[0].removeprefix("usage:")
    # Metavars of options (NAME=DIR, V1,V2,..., {a,b}) are neither options nor positionals.
    return set(_OPTION.findall(usage)) | set(_METAVAR.findall(usage))


@pytest.mark.parametrize("command", sorted(USAGE))
def test_every_subcommand_help_exits_0_and_names_its_options(
        command: str, capsys: pytest.CaptureFixture[str],
        monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("COLUMNS", "72")  # wrapped usage lines must not matter
    with pytest.raises(SystemExit) as exc:
        main([command, "--help"])
    assert exc.value.code == 0
    out, err = capsys.readouterr()
    assert err == ""
    assert out.startswith(f"usage: urdfkit {command} ")
    assert _usage_words(out) == USAGE[command]
    options = out.split("\noptions:\n", 1)[1]
    for spelling in (USAGE[command] | LONG.get(command, set())) - {"FILE", "NAME:=VALUE",
                                                                   "TABLE.json"}:
        assert re.search(rf"^ +(?:\S+ )*?{re.escape(spelling)}\b", options, re.M), spelling


def test_top_level_help_lists_every_command_in_order() -> None:
    # Through `python -m urdfkit`, so __main__.py is exercised as well.
    res = subprocess.run([sys.executable, "-m", "urdfkit", "--help"], capture_output=True,
                         text=True, check=False, env={**os.environ, "COLUMNS": "100"})
    assert res.returncode == 0, res.stderr
    listed = re.findall(r"^    (\S+)(?:  |$)", res.stdout, re.M)  # a long name wraps
    assert listed == ["check", "info", "tree", "fk", "ik", "xacro", "plot", "view", "dh",
                      "dh2urdf", "attach", "reroot", "merge-fixed", "prefix", "rename",
                      "scale", "diff", "mjcf", "fmt", "fix"]


def test_version_flag_and_hatch_version_file(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    assert capsys.readouterr().out == f"urdfkit {urdfkit.__version__}\n"
    # hatch reads [tool.hatch.version] path with its default pattern; that file must hold
    # the version the package reports.
    pyproject = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    section = re.search(r'^\[tool\.hatch\.version\]\npath = "([^"]+)"$', pyproject, re.M)
    assert section is not None
    path = ROOT / section[1]
    assert path.name == "_version.py"
    found = re.search(r"(?im)^(?:__version__|VERSION) *= *(['\"])v?(?P<version>.+?)\1",
                      path.read_text(encoding="utf-8"))
    assert found is not None and found["version"] == urdfkit.__version__


# Lower layers a CLI module may import from (``from ..X import``); ``from .. import`` is the
# top-level package, an upward import.
_LOWER = {"errors", "model", "parse", "resolve", "write", "kinematics", "dh", "ik", "plot",
          "_version", "_so3", "_fileio", "_json", "diff", "edit", "mjcf", "view"}


def _cli_modules() -> list[str]:
    return sorted(p.stem for p in (ROOT / "src" / "urdfkit" / "cli").glob("*.py"))


def _bad_imports(source: str, module: str, groups: set[str]) -> list[str]:
    """The imports in ``source`` (the text of cli/``module``.py) that break the layering."""
    bad: list[str] = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            bad += [a.name for a in node.names if a.name.split(".")[0] == "urdfkit"]
        elif isinstance(node, ast.ImportFrom):
            target = node.module or ""
            if node.level == 0:
                ok = target.split(".")[0] != "urdfkit"
            elif node.level == 1:
                # Group modules use _common only; __init__ also imports the group modules.
                names = {target.split(".")[0]} if target else {a.name for a in node.names}
                ok = names <= ({"_common"} | (groups if module == "__init__" else set()))
            else:
                ok = node.level == 2 and target.split(".")[0] in _LOWER
            if not ok:
                bad.append(f"{'.' * node.level}{target} (line {node.lineno})")
    return bad


@pytest.mark.parametrize("module", _cli_modules())
def test_cli_modules_import_only_lower_layers(module: str) -> None:
    path = ROOT / "src" / "urdfkit" / "cli" / f"{module}.py"
    groups = set(_cli_modules()) - {"__init__", "_common"}
    assert groups >= {"check", "inspect", "fk", "xacro", "plot", "dh"}
    bad = _bad_imports(path.read_text(encoding="utf-8"), module, groups)
    assert not bad, f"cli/{module}.py imports {bad}"


def test_layering_rule_rejects_upward_and_sideways_imports() -> None:
    # Each of these lines breaks the rule: the top-level package, a higher layer by absolute
    # name, one group module importing another, a package level above urdfkit.
    source = ("from .. import __version__\nimport urdfkit.parse\nfrom . import fk\n"
              "from ...x import y\nfrom ..cli import main\n")
    assert len(_bad_imports(source, "check", {"check", "fk"})) == 5
    # ... and these keep it.
    ok = "from ..parse import load\nfrom ._common import EXIT_OK\nimport sys\n"
    assert _bad_imports(ok, "check", {"check", "fk"}) == []
    assert _bad_imports("from . import check, fk\n", "__init__", {"check", "fk"}) == []
