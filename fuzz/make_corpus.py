"""Fill ``fuzz/corpus/`` with seed inputs: every example-robot-data URDF and the quirks corpus."""

from __future__ import annotations

import importlib.metadata
import shutil
from pathlib import Path

HERE = Path(__file__).resolve().parent
QUIRKS = HERE.parent / "tests" / "data" / "quirks"


def main() -> None:
    out = HERE / "corpus"
    out.mkdir(exist_ok=True)
    n = 0
    files = importlib.metadata.distribution("example-robot-data").files or []
    for f in files:
        if str(f).endswith(".urdf"):
            shutil.copyfile(Path(str(f.locate())), out / f"erd_{Path(str(f)).name}")
            n += 1
    for p in sorted(QUIRKS.glob("*.urdf")):
        shutil.copyfile(p, out / f"quirk_{p.name}")
        n += 1
    print(f"{n} seed files in {out}")


if __name__ == "__main__":
    main()
