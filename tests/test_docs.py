"""The documentation: the code table matches CODES, every page is in the nav, and
``mkdocs build --strict`` passes (it generates the images and fails on any warning)."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from conftest import ROOT
from urdfkit.errors import CODES

DOCS = ROOT / "docs"
BEGIN = "<!-- codes-table:begin"
END = "<!-- codes-table:end -->"


def _cells(row: str) -> list[str]:
    """The cells of a Markdown table row; ``\\|`` is a literal pipe."""
    parts = re.split(r"(?<!\\)\|", row.strip())[1:-1]
    return [p.strip().replace("\\|", "|") for p in parts]


def _unquote(cell: str) -> str:
    m = re.fullmatch(r"(`+) ?(.*?) ?\1", cell)
    return m.group(2) if m else cell


def table_rows() -> list[list[str]]:
    text = (DOCS / "errors.md").read_text(encoding="utf-8")
    start = text.index(BEGIN)
    block = text[text.index("\n", start) + 1:text.index(END)]
    lines = [ln for ln in block.splitlines() if ln.startswith("|")]
    assert _cells(lines[0])[0] == "Code" and set(lines[1]) <= set("|-")
    return [_cells(ln) for ln in lines[2:]]


def test_code_table_equals_codes() -> None:
    rows = table_rows()
    assert [_unquote(r[0]) for r in rows] == list(CODES), "run python docs/_gen_codes.py"
    for code, severity, lenient, strict, summary, example in rows:
        entry = CODES[_unquote(code)]
        assert severity == entry.severity.value
        expected = "raises" if entry.fatal else "loads, warns"
        if entry.fatal and entry.kinematic_only:  # see "What can be fatal" in errors.md
            expected = "raises in a kinematic element; elsewhere loads, warns (element kept)"
        assert lenient == expected
        assert strict == "raises"
        assert summary == entry.summary
        assert _unquote(example) == entry.example


def test_gen_codes_check_passes() -> None:
    res = subprocess.run([sys.executable, str(DOCS / "_gen_codes.py"), "--check"],
                         capture_output=True, text=True, check=False)
    assert res.returncode == 0, res.stderr


class _Loader(yaml.SafeLoader):
    pass


_Loader.add_multi_constructor("!", lambda loader, suffix, node: None)


def nav_pages() -> list[str]:
    config = yaml.load((ROOT / "mkdocs.yml").read_text(encoding="utf-8"), Loader=_Loader)
    pages: list[str] = []

    def walk(items: list[object]) -> None:
        for item in items:
            value = next(iter(item.values())) if isinstance(item, dict) else item
            if isinstance(value, list):
                walk(value)
            else:
                pages.append(str(value))

    walk(config["nav"])
    return pages


def test_every_page_is_in_the_nav() -> None:
    pages = nav_pages()
    assert len(pages) == len(set(pages))
    on_disk = {p.relative_to(DOCS).as_posix() for p in DOCS.rglob("*.md")}
    assert set(pages) == on_disk


@pytest.fixture(scope="module")
def site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The site built once by ``mkdocs build --strict``, shared by the tests below."""
    out = tmp_path_factory.mktemp("docs") / "site"
    env = {**os.environ, "NO_MKDOCS_2_WARNING": "1", "MPLBACKEND": "Agg"}
    res = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict",
                          "-f", str(ROOT / "mkdocs.yml"), "-d", str(out)],
                         cwd=ROOT, env=env, capture_output=True, text=True, timeout=300,
                         check=False)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "WARNING" not in res.stderr, res.stderr
    return out


@pytest.mark.slow
def test_mkdocs_build_strict(site: Path) -> None:
    for name in ("planar2.png", "ur5.png"):
        png = site / "images" / "generated" / name
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert png.stat().st_size > 10_000
    errors_html = (site / "errors" / "index.html").read_text(encoding="utf-8")
    assert all(f"<code>{code}</code>" in errors_html for code in CODES)
    api_html = (site / "api" / "index.html").read_text(encoding="utf-8")
    for name in ("urdfkit.parse.load", "urdfkit.plot.plot", "urdfkit.testing.assert_valid",
                 "urdfkit.kinematics.forward.fk"):
        assert f'id="{name}"' in api_html
    # nothing generated into the source tree
    assert not (DOCS / "images" / "generated").exists()


# A Sphinx role left in a docstring, as mkdocstrings renders it: ``:class:`Robot` ``
# becomes ``:class:<code>Robot</code>``.
ROLE = re.compile(r":(?:class|func|meth|attr|data|mod|exc|obj):(?:`|<code>)")


@pytest.mark.slow
def test_no_raw_role_markers_in_built_pages(site: Path) -> None:
    pages = sorted(site.rglob("*.html"))
    assert site / "api" / "index.html" in pages
    found = {p.relative_to(site).as_posix(): len(ROLE.findall(p.read_text(encoding="utf-8")))
             for p in pages}
    assert {page: n for page, n in found.items() if n} == {}
    # nor reST literal-block markers: ``text::`` + indented block is a fenced block in Markdown
    literal = [page for page in found if "::</p>" in (site / page).read_text(encoding="utf-8")]
    assert literal == []


def _prose_links(html: str, target: str) -> int:
    """Links to ``#target`` written in docstring prose (``[`X`][target]``): autorefs
    renders them as ``<a ... href="#target"><code>X</code></a>``, while the links in
    signatures and parameter tables put the ``<code>`` outside the ``<a>``."""
    pattern = rf'<a [^>]*href="#{re.escape(target)}"[^>]*><code>'
    return len(re.findall(pattern, html))


@pytest.mark.slow
def test_api_docstrings_cross_reference_the_rendered_objects(site: Path) -> None:
    html = (site / "api" / "index.html").read_text(encoding="utf-8")
    for target in ("urdfkit.model.Robot", "urdfkit.errors.URDFError",
                   "urdfkit.kinematics.forward.fk", "urdfkit.dh.DHTable", "urdfkit.errors.CODES",
                   "urdfkit.kinematics.tree.KinematicTree", "urdfkit.plot.plot"):
        assert f'id="{target}"' in html, target
        assert _prose_links(html, target) > 0, target
    # every prose link lands on an object the page renders
    ids = set(re.findall(r'id="(urdfkit[^"]*)"', html))
    targets = set(re.findall(r'<a [^>]*href="#(urdfkit[^"]*)"[^>]*><code>', html))
    assert targets and targets <= ids, targets - ids


def test_no_sphinx_roles_in_docstrings() -> None:
    """The docstrings use Markdown cross-references (docs/api.md, "Docstrings")."""
    role = re.compile(r":(?:class|func|meth|attr|data|mod|exc|obj):`")
    hits = [f"{p.relative_to(ROOT).as_posix()}:{i}"
            for p in sorted((ROOT / "src" / "urdfkit").rglob("*.py"))
            for i, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1)
            if role.search(line)]
    assert hits == []
