"""Coverage-guided fuzzing of ``urdfkit.loads`` with atheris (libFuzzer for Python).

Contract checked on every input: ``loads`` returns a Robot or raises URDFError (nothing
else escapes, in either policy), and a returned robot survives ``dumps``/``loads`` equal.
Anything else is a crash that libFuzzer saves as ``crash-<sha1>`` for replay.

Run (see fuzz/README.md)::

    python fuzz/fuzz_load.py fuzz/corpus -max_total_time=3600
    python fuzz/fuzz_load.py --replay crash-<sha1> fuzz/corpus   # check inputs once

libFuzzer treats a directory argument as a corpus to grow: use ``--replay`` to check
files without fuzzing (and without writing anything).
"""

from __future__ import annotations

import contextlib
import sys
import warnings
from pathlib import Path

import urdfkit
from urdfkit import URDFError, URDFWarning


def _equal(a: urdfkit.Robot, b: urdfkit.Robot) -> bool:
    if a == b:
        return True
    ta, tb = urdfkit.dumps(a), urdfkit.dumps(b)  # NaN != NaN: compare the written text
    return ta == tb and "nan" in ta.lower()


def check(data: bytes) -> None:
    """Raise AssertionError (or whatever escaped) when ``data`` breaks the contract."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", URDFWarning)
        try:
            robot = urdfkit.loads(data, source="fuzz.urdf")
        except URDFError as err:
            assert err.diagnostics, "URDFError without diagnostics"
            robot = None
        with contextlib.suppress(URDFError):
            urdfkit.loads(data, source="fuzz.urdf", strict=True)
        if robot is None:
            return
        again = urdfkit.loads(urdfkit.dumps(robot), source="fuzz-written.urdf")
    if not _equal(again, robot):
        raise AssertionError("loads(dumps(robot)) != robot")


def replay(paths: list[Path]) -> int:
    """Check every file (directories recursively) once, without fuzzing."""
    n = 0
    for f in paths:
        for p in sorted(f.rglob("*")) if f.is_dir() else [f]:
            if p.is_file():
                check(p.read_bytes())
                n += 1
    print(f"replayed {n} file(s): the contract holds")
    return 0


def main(argv: list[str]) -> int:
    if "--replay" in argv:  # never write into the given directories
        return replay([Path(a) for a in argv[1:] if not a.startswith("-")])
    try:
        import atheris
    except ImportError:
        print("atheris is not installed: pip install atheris (or use --replay FILE...)",
              file=sys.stderr)
        return 2
    atheris.instrument_all()
    atheris.Setup(argv, check)
    atheris.Fuzz()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
