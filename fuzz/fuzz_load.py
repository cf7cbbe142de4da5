"""Coverage-guided fuzzing of ``urdfkit.loads`` with atheris (libFuzzer for Python).

Contract checked on every input: ``loads`` returns a Robot or raises URDFError (nothing
else escapes, in either policy), and a returned robot survives ``dumps``/``loads`` equal.
Anything else is a crash that libFuzzer saves as ``crash-<sha1>`` for replay.

Run (see fuzz/README.md)::

    python fuzz/fuzz_load.py fuzz/corpus -max_total_time=3600
    python fuzz/fuzz_load.py crash-<sha1>          # replay one input

Without atheris installed, the script replays the files given on the command line.
"""

from __future__ import annotations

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
        try:
            urdfkit.loads(data, source="fuzz.urdf", strict=True)
        except URDFError:
            pass
        if robot is None:
            return
        again = urdfkit.loads(urdfkit.dumps(robot), source="fuzz-written.urdf")
    if not _equal(again, robot):
        raise AssertionError("loads(dumps(robot)) != robot")


def main(argv: list[str]) -> int:
    try:
        import atheris
    except ImportError:
        files = [Path(a) for a in argv[1:] if not a.startswith("-")]
        if not files:
            print("atheris is not installed: pip install atheris (or give files to replay)",
                  file=sys.stderr)
            return 2
        for f in files:
            for p in sorted(f.rglob("*")) if f.is_dir() else [f]:
                if p.is_file():
                    check(p.read_bytes())
        print(f"replayed {len(files)} path(s): contract holds")
        return 0
    atheris.instrument_all()
    atheris.Setup(argv, check)
    atheris.Fuzz()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
