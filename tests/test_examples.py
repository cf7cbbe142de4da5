"""Every script in examples/ runs, in a fresh folder, and prints what it promises.

Scripts are found by globbing, so a new example is tested as soon as it exists; the
ones listed in EXPECTED must also print the given lines.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import EXAMPLES, ROOT

SCRIPTS = sorted(EXAMPLES.glob("*.py"))

#: Text each script must print (hand-derived where it is a number: the planar arm's end
#: at q = [0, pi/4] is at (1 + cos 45°, sin 45°, 0) = (1.707107, 0.707107, 0)).
EXPECTED: dict[str, list[str]] = {
    "load_and_inspect.py": ["robot 'planar2': 4 links, 3 joints, dof 2",
                            "configuration order: q1, q2",
                            "round trip equal: True",
                            "warning: [bad-rgba]"],
    "fk_planar2.py": ["[ 0.707107  0.707107  0.        0.707107]",
                      "end       at [1.707107, 0.707107, 0.0]"],
    "batch_fk.py": ["end-effector poses: shape (10000, 4, 4)",
                    "all links for 100 configurations: shape (100, 13, 4, 4)"],
    "plot_planar2.py": ["end link drawn at [1.707107, 0.707107, 0.0]", "wrote planar2.png"],
    "test_my_robot.py": ["10 passed"],
    # hand-derived: the finger is 0.02 + 0.05 m out along tool0's z and 0.03 m along x; the
    # lumped centre of mass is (1.5 * 0.2 + 0.2 * 0.4) / 1.7 = 0.223529 m
    "edit_robot.py": ['+        <limit effort="87.0" lower="-3.0718" upper="0.1" velocity="2.175"/>',
                      "finger in tool0: [0.03, 0.0, 0.07]",
                      "poses kept to 1e-12 over 200 configurations: True",
                      "CAD export: 5 links -> 3: base, arm, tool_frame",
                      "arm + bracket: 1.7 kg, centre of mass z = 0.223529 m"],
}

#: Files each script must leave in its working folder.
OUTPUTS: dict[str, list[str]] = {"plot_planar2.py": ["planar2.png"]}


def test_examples_found() -> None:
    assert {p.name for p in SCRIPTS} >= set(EXPECTED)


@pytest.mark.parametrize("script", SCRIPTS, ids=[p.name for p in SCRIPTS])
def test_example_runs(script: Path, tmp_path: Path) -> None:
    env = {**os.environ, "MPLBACKEND": "Agg"}
    env.pop("DISPLAY", None)
    res = subprocess.run([sys.executable, str(script)], cwd=tmp_path, env=env,
                         capture_output=True, text=True, timeout=300, check=False)
    assert res.returncode == 0, f"{script.name} failed:\n{res.stdout}\n{res.stderr}"
    assert "Traceback" not in res.stderr
    for text in EXPECTED.get(script.name, []):
        assert text in res.stdout, f"{script.name} did not print {text!r}:\n{res.stdout}"
    for name in OUTPUTS.get(script.name, []):
        out = tmp_path / name
        assert out.is_file() and out.stat().st_size > 0, f"{script.name} wrote no {name}"
    # examples must not write into the checkout
    assert not (ROOT / "examples" / "planar2.png").exists()
