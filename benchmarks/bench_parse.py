"""Parse speed: urdfkit.load next to raw lxml and the Python URDF parsers.

Times, in one run, the median of repeated loads of the same file by each tool
and prints each median (ms) with its ratio to a raw ``lxml.etree.parse`` of
that file (the floor any lxml-based parser pays).  The ``lxml+walk`` column
parses and then reads every node's tag, attributes and line once: what any
model builder on lxml's Python API pays before it builds anything.  The
``lxml+objects`` column also builds urdfkit's model objects for the links,
joints and materials, checking nothing (``_floor.py``): what the objects cost
without the checks.  Files: the largest URDF that
example-robot-data ships (tiago_dual.urdf), panda.urdf, and a generated robot
of 5,000 links with inertials, visuals, collisions and joint limits.

Run:  python benchmarks/bench_parse.py [--quick] [--links N]
"""

from __future__ import annotations

import argparse
import tempfile
import warnings
from collections.abc import Callable
from pathlib import Path

import _common as c
import _floor
from lxml import etree

import urdfkit

Loader = Callable[[Path], object]

#: urdfkit.load should stay within this factor of a raw lxml parse.
TARGET = 3.0


def generate_robot(n_links: int, path: Path, branch: int = 100) -> Path:
    """Write a URDF of ``n_links`` links to ``path``: branches of ``branch`` links
    hanging off the base, so the depth stays bounded (recursive parsers cope).

    Each link has an inertial, a visual (box, cylinder or sphere with a material)
    and a collision; joints cycle through revolute, prismatic, continuous and fixed,
    with limits, axes and origins.
    """
    shapes = ('<box size="0.1 0.05 0.2"/>', '<cylinder radius="0.03" length="0.25"/>',
              '<sphere radius="0.04"/>')
    types = ("revolute", "prismatic", "continuous", "fixed")
    out = ['<?xml version="1.0"?>', '<robot name="generated">',
           '  <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>',
           '  <material name="blue"><color rgba="0.1 0.2 0.8 1"/></material>']
    for i in range(n_links):
        shape = shapes[i % 3]
        mat = ("grey", "blue")[i % 2]
        out.append(
            f'  <link name="link{i}">\n'
            f'    <inertial><origin xyz="0 0 {0.01 * (i % 7):.2f}" rpy="0 0 0"/>'
            f'<mass value="{1.0 + 0.001 * i:.3f}"/>'
            f'<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial>\n'
            f'    <visual name="v{i}"><origin xyz="0 0 0.1" rpy="0.1 0 0"/>'
            f'<geometry>{shape}</geometry><material name="{mat}"/></visual>\n'
            f'    <collision><origin xyz="0 0 0.1" rpy="0 0 0"/>'
            f'<geometry>{shape}</geometry></collision>\n'
            f'  </link>')
        if i == 0:
            continue
        parent = 0 if i % branch == 1 else i - 1
        jt = types[i % 4]
        axis = ("1 0 0", "0 1 0", "0 0 1")[i % 3]
        limit = ""
        if jt in ("revolute", "prismatic"):
            limit = '<limit lower="-1.5" upper="1.5" effort="10" velocity="2"/>'
        elif jt == "continuous":
            limit = '<limit effort="10" velocity="2"/>'
        moving = "" if jt == "fixed" else (
            f'<axis xyz="{axis}"/>{limit}<dynamics damping="0.1" friction="0.01"/>')
        out.append(
            f'  <joint name="joint{i}" type="{jt}">'
            f'<parent link="link{parent}"/><child link="link{i}"/>'
            f'<origin xyz="0.01 0.02 0.3" rpy="0 0.05 {0.001 * i:.3f}"/>{moving}</joint>')
    out.append("</robot>\n")
    path.write_text("\n".join(out), encoding="utf-8")
    return path


def _loaders() -> tuple[dict[str, Loader | str], list[str]]:
    """Each tool's load function (or why it is unavailable), and the distributions to report."""
    tools: dict[str, Loader | str] = {}

    tools["lxml"] = lambda p: etree.parse(str(p))

    def lxml_walk(p: Path) -> object:
        # The least an lxml-based model builder does: parse, then read every node's tag,
        # attributes and line once (a floor for the parsers below, not a parser).
        tree = etree.parse(str(p))
        for el in tree.getroot().iter():
            el.tag, el.items(), el.sourceline
        return tree

    tools["lxml+walk"] = lxml_walk
    tools["lxml+objects"] = _floor.build

    def load_urdfkit(p: Path) -> object:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", urdfkit.URDFWarning)
            return urdfkit.load(p)

    tools["urdfkit"] = load_urdfkit

    pin = c.peer("pinocchio")
    tools["pinocchio"] = (lambda p: pin.buildModelFromUrdf(str(p))) if pin else c.NOT_INSTALLED

    ydf = c.peer("yourdfpy")
    if ydf is not None:
        def load_yourdfpy(p: Path) -> object:
            return ydf.URDF.load(str(p), build_scene_graph=False, load_meshes=False,
                                 build_collision_scene_graph=False,
                                 load_collision_meshes=False)
        tools["yourdfpy"] = load_yourdfpy
    else:
        tools["yourdfpy"] = c.NOT_INSTALLED

    upp = c.peer("urdf_parser_py.urdf")
    if upp is not None:
        core = c.peer("urdf_parser_py.xml_reflection.core")
        if core is not None:  # it reports every unknown tag on stderr; keep the table readable
            core.on_error = lambda message: None
        tools["urdf_parser_py"] = lambda p: upp.URDF.from_xml_string(p.read_bytes())
    else:
        tools["urdf_parser_py"] = c.NOT_INSTALLED

    urchin = c.peer("urchin")
    tools["urchin"] = ((lambda p: urchin.URDF.load(str(p), lazy_load_meshes=True))
                       if urchin else c.NOT_INSTALLED)
    dists = ["urdfkit", "lxml", "pin", "yourdfpy", "urdf-parser-py", "urchin"]
    return tools, dists


def run(files: list[tuple[str, Path]], quick: bool, warm: bool = False) -> str:
    """Time every tool on every file; return the table text.

    ``warm``: precede every sample with an untimed load by the same tool, so each tool
    is timed in its own steady state rather than right after another tool's run.
    """
    tools, _ = _loaders()
    names = list(tools)
    headers = ["file", "links"] + [f"{n} ms (x lxml)" if n != "lxml" else "lxml ms"
                                   for n in names]
    rows = []
    verdicts: list[str] = []
    opts = {"repeats": 3, "min_sample": 0.005, "budget": 1.0} if quick else \
        {"repeats": 11, "min_sample": 0.1, "budget": 15.0}
    for label, path in files:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", urdfkit.URDFWarning)
            n_links = len(urdfkit.load(path).links)
        times: dict[str, float | str] = {}
        ready: dict[str, Callable[[], object]] = {}
        for name, fn in tools.items():
            if isinstance(fn, str):
                times[name] = fn
                continue
            try:
                with c.silenced():
                    fn(path)  # fail here, not inside the timer
                ready[name] = lambda fn=fn, path=path: fn(path)
            except Exception as err:
                times[name] = c.short_error(err)
        with c.silenced():
            times.update(c.measure_many(ready, warm_each=warm, **opts))
        base = times["lxml"]
        row = [label, str(n_links)]
        for name in names:
            t = times[name]
            if isinstance(t, str):
                row.append(t)
            elif name == "lxml":
                row.append(c.fmt_ms(t))
            else:
                ratio = f"{t / base:.2f}x" if isinstance(base, float) else "?"
                row.append(f"{c.fmt_ms(t)} ({ratio})")
        rows.append(row)
        u = times["urdfkit"]
        if isinstance(u, float) and isinstance(base, float):
            ok = "met" if u / base <= TARGET else "NOT met"
            verdicts.append(f"- {label}: urdfkit {u / base:.2f}x lxml "
                            f"(target <= {TARGET:g}x: {ok})")
    return c.table(headers, rows) + "\n\ntarget:\n" + "\n".join(verdicts)


def main(argv: list[str] | None = None) -> int:
    """Entry point: parse arguments, time, print the environment and the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true",
                    help="small files, few repeats (a smoke run; numbers are rough)")
    ap.add_argument("--warm", action="store_true",
                    help="time each tool in its steady state: one untimed load before "
                         "every sample (on a virtual machine the large files' times then "
                         "depend less on what ran before)")
    ap.add_argument("--links", type=int, default=None,
                    help="links of the generated robot (default 5000; 200 with --quick)")
    args = ap.parse_args(argv)
    n_gen = args.links or (200 if args.quick else 5000)
    _, dists = _loaders()
    print("# urdfkit parse benchmark" + (" (--quick: rough numbers)" if args.quick else ""))
    print(c.environment(dists))
    print("median time per load; (x lxml) = that time / raw lxml.etree.parse of the same file"
          + ("; --warm: an untimed load by the same tool before every sample" if args.warm
             else ""))
    print()
    with tempfile.TemporaryDirectory() as tmp:
        files: list[tuple[str, Path]] = []
        for name in ([] if args.quick else ["tiago_dual.urdf"]) + ["panda.urdf"]:
            p = c.example_robot_data_file(name)
            if p is None:
                print(f"{name}: example-robot-data {c.NOT_INSTALLED}, skipped")
            else:
                files.append((name, p))
        files.append((f"generated {n_gen} links",
                      generate_robot(n_gen, Path(tmp) / f"generated_{n_gen}.urdf")))
        print(run(files, args.quick, args.warm))
    return 0


if __name__ == "__main__":
    c.exit_now(main())
