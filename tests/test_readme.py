"""The README's Python example runs as written, and its Quick start has two commands."""

from __future__ import annotations

import re
import subprocess
import sys

from conftest import ROOT

README = (ROOT / "README.md").read_text(encoding="utf-8")


def test_first_look_example_runs() -> None:
    m = re.search(r"^## A first look\n.*?^```python\n(.*?)^```", README, re.M | re.S)
    assert m, "README lost its 'A first look' example"
    res = subprocess.run([sys.executable, "-c", m.group(1)], cwd=ROOT, capture_output=True,
                         text=True, check=False)
    assert res.returncode == 0, res.stderr
    out = res.stdout.splitlines()
    # The values the comments in the README promise, derived by hand for the planar arm.
    assert out[0] == "base_link ('q1', 'q2') 2"
    assert out[1].split() == ["[1.70710678", "0.70710678", "0.", "]"] or \
        out[1].startswith("[1.70710678 0.70710678 0.")
    assert out[-2] == "Rz(q1) Tx(1) Rz(q2) Tx(1)"
    # The edit moves q2 from 1 m to 2 m along link1's x; the tool adds its 1 m.
    assert out[-1] == "[3. 0. 0.]"


def test_quick_start_holds_two_commands() -> None:
    m = re.search(r"^#+ *quick ?start.*?^```(?:sh|bash)\n(.*?)^```", README, re.I | re.M | re.S)
    assert m
    commands = [ln for ln in m.group(1).splitlines() if ln.strip() and not ln.startswith("#")]
    assert len(commands) == 2
    assert commands[1].endswith("python -m pytest")
