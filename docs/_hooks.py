"""mkdocs hooks: generated images and the diagnostic-code table.

* ``on_files`` draws the figures the pages show (the planar arm at q = [0, pi/4] and
  UR5 from example-robot-data) with :func:`urdfkit.plot` and adds them to the site as
  ``images/generated/*.png``; nothing is written into ``docs/``.
* ``on_page_markdown`` fills the code table of errors.md from
  ``urdfkit.errors.CODES`` and warns (so ``mkdocs build --strict`` fails) when the
  committed table is stale.
* Links from a page to files of the repository outside ``docs/`` (such as
  ``../tests/data/quirks/case.urdf``) are served as copies under ``repo/`` in the site,
  so they work there as in a repository browser; a link to a file that does not exist
  is left alone, and the strict build reports it.
"""

from __future__ import annotations

import importlib.metadata
import importlib.util
import io
import logging
import math
import posixpath
import re
import warnings
from pathlib import Path
from typing import Any

log = logging.getLogger("mkdocs.hooks.urdfkit")

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent


def _gen_codes() -> Any:
    spec = importlib.util.spec_from_file_location("_gen_codes", DOCS / "_gen_codes.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _erd_file(name: str) -> Path:
    files = importlib.metadata.distribution("example-robot-data").files or []
    for f in files:
        if str(f).endswith("/" + name):
            return Path(str(f.locate()))
    raise FileNotFoundError(f"example-robot-data does not ship {name}")


def _png(result: Any) -> bytes:
    buf = io.BytesIO()
    result.savefig(buf, format="png", dpi=110)
    return buf.getvalue()


def _planar2() -> bytes:
    import urdfkit

    robot = urdfkit.load(ROOT / "examples" / "planar2_visual.urdf")
    result = urdfkit.plot(robot, [0.0, math.pi / 4], elev=35, azim=-70,
                          title="planar2 at q = [0, pi/4]")
    return _png(result)


def _ur5() -> bytes:
    import urdfkit

    path = _erd_file("ur5_robot.urdf")
    share = path.parents[3]  # .../share/example-robot-data
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", urdfkit.URDFWarning)
        robot = urdfkit.load(path, packages={"example-robot-data": share})
    q = [0.0, -math.pi / 3, math.pi / 2, -math.pi / 2, -math.pi / 2, 0.0]
    result = urdfkit.plot(robot, q, geometry="collision", elev=20, azim=-50,
                          title="UR5 (collision meshes)")
    return _png(result)


def _mjcf_so100() -> bytes:
    spec = importlib.util.spec_from_file_location("_mjcf_image", DOCS / "_mjcf_image.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    image: bytes = module.render()
    return image


#: site path -> function drawing it
IMAGES = {
    "images/generated/planar2.png": _planar2,
    "images/generated/ur5.png": _ur5,
    "images/generated/mjcf_so100.png": _mjcf_so100,
}


_LINK = re.compile(r"(\]\()([^)\s#]+)([^)]*\))")


def _repo_target(page_uri: str, target: str) -> str | None:
    """``target`` as a repository path when a page link leaves ``docs/`` to a real file."""
    if "://" in target or target.startswith(("/", "#", "mailto:")):
        return None
    joined = posixpath.normpath(posixpath.join(posixpath.dirname(page_uri), target))
    if not joined.startswith("../"):
        return None
    rel = joined[3:]
    path = ROOT / rel
    if rel.startswith("..") or not path.is_file():
        return None
    return rel


def _repo_links(markdown: str, page_uri: str) -> tuple[str, set[str]]:
    found: set[str] = set()

    def sub(m: re.Match[str]) -> str:
        rel = _repo_target(page_uri, m.group(2))
        if rel is None:
            return m.group(0)
        found.add(rel)
        up = "../" * page_uri.count("/")
        return f"{m.group(1)}{up}repo/{rel}{m.group(3)}"

    return _LINK.sub(sub, markdown), found


def on_files(files: Any, config: Any) -> Any:
    from mkdocs.structure.files import File

    for uri, draw in IMAGES.items():
        files.append(File.generated(config, uri, content=draw()))
    repo_files: set[str] = set()
    for f in list(files):
        if f.src_uri.endswith(".md") and f.abs_src_path:
            text = Path(f.abs_src_path).read_text(encoding="utf-8")
            repo_files |= _repo_links(text, f.src_uri)[1]
    for rel in sorted(repo_files):
        files.append(File.generated(config, f"repo/{rel}", abs_src_path=str(ROOT / rel)))
    return files


def on_page_markdown(markdown: str, page: Any, config: Any, files: Any) -> str:
    markdown = _repo_links(markdown, page.file.src_uri)[0]
    if page.file.src_uri != "errors.md":
        return markdown
    gen = _gen_codes()
    fresh: str = gen.render(markdown)
    if fresh != markdown:
        log.warning("docs/errors.md: the diagnostic-code table differs from "
                    "urdfkit.errors.CODES; run python docs/_gen_codes.py")
    return fresh
