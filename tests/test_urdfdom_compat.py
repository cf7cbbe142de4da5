"""docs/compatibility.md matches what urdfdom (through pinocchio) and urdfkit do today.

The table in the page lists, for each quirks-corpus case, urdfdom's verdict (``accepts`` when
``pinocchio.buildModelFromUrdf`` returns a model, ``rejects`` when it raises) and urdfkit's
in each policy.  This test runs both parsers on every case; when either changes behaviour
the page must be updated in the same commit, so the documentation cannot drift.
"""

from __future__ import annotations

import json
import re
import warnings
from pathlib import Path

import pinocchio as pin
import pytest

import urdfkit
from urdfkit import URDFError, URDFWarning

ROOT = Path(__file__).resolve().parent.parent
QUIRKS = ROOT / "tests" / "data" / "quirks"
DOC = ROOT / "docs" / "compatibility.md"
EXPECT = json.loads((QUIRKS / "expectations.json").read_text(encoding="utf-8"))

_ROW = re.compile(r"^\| \[(?P<name>[\w-]+)\]\([^)]*\) \| (?P<urdfdom>accepts|rejects) \| "
                  r"(?P<lenient>loads|raises) \| (?P<strict>loads|raises) \| (?P<codes>[^|]*) \| "
                  r"(?P<why>.*) \|$")


def _table() -> dict[str, dict[str, str]]:
    text = DOC.read_text(encoding="utf-8")
    body = text.split("<!-- compat-table:begin -->", 1)[1].split("<!-- compat-table:end -->")[0]
    rows: dict[str, dict[str, str]] = {}
    for line in body.strip().splitlines()[2:]:  # skip the header and the rule
        m = _ROW.match(line)
        assert m, f"malformed table row: {line}"
        assert m["name"] not in rows, f"duplicate row {m['name']}"
        rows[m["name"]] = m.groupdict()
    return rows


TABLE = _table()


def _urdfdom_verdict(path: Path) -> str:
    try:
        pin.buildModelFromUrdf(str(path))
    except (ValueError, RuntimeError):
        return "rejects"
    return "accepts"


def _urdfkit_verdict(path: Path, strict: bool) -> tuple[str, list[str]]:
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", URDFWarning)
            robot = urdfkit.load(path, strict=strict)
    except URDFError as err:
        return "raises", [d.code for d in err.diagnostics]
    return "loads", [d.code for d in robot.diagnostics]


def test_table_covers_the_corpus() -> None:
    assert set(TABLE) == set(EXPECT) == {p.stem for p in QUIRKS.glob("*.urdf")}


def test_summary_counts_match_the_table() -> None:
    text = DOC.read_text(encoding="utf-8")
    groups = {
        "both accept, urdfkit reports nothing": ("accepts", "loads", "loads"),
        "both reject": ("rejects", "raises", "raises"),
        "urdfdom accepts; urdfkit loads with a diagnostic, strict raises":
            ("accepts", "loads", "raises"),
        "urdfdom accepts; urdfkit raises even leniently": ("accepts", "raises", "raises"),
        "urdfdom rejects; urdfkit loads leniently, strict raises": ("rejects", "loads", "raises"),
        "urdfdom rejects; urdfkit loads even strictly": ("rejects", "loads", "loads"),
    }
    total = 0
    for label, key in groups.items():
        m = re.search(rf"^\| {re.escape(label)} \| (\d+) \|$", text, re.M)
        assert m, label
        n = sum((r["urdfdom"], r["lenient"], r["strict"]) == key for r in TABLE.values())
        assert int(m[1]) == n, label
        total += n
    assert total == len(TABLE)


@pytest.mark.parametrize("name", sorted(TABLE))
def test_row_matches_both_parsers(name: str) -> None:
    row = TABLE[name]
    path = QUIRKS / f"{name}.urdf"
    assert _urdfdom_verdict(path) == row["urdfdom"], "urdfdom's verdict changed"
    lenient, codes = _urdfkit_verdict(path, strict=False)
    strict, _ = _urdfkit_verdict(path, strict=True)
    assert (lenient, strict) == (row["lenient"], row["strict"])
    shown = re.findall(r"`([\w-]+)`", row["codes"])
    assert shown == (codes if lenient == "loads" else codes[:1])
    agree = (row["urdfdom"], lenient, strict) in (("accepts", "loads", "loads"),
                                                  ("rejects", "raises", "raises"))
    assert bool(row["why"].strip()) != agree, "a difference needs a reason, an agreement none"
