"""The public API as text: every public name of every public module, with its signature.

``tests/test_api.py`` compares this with ``tests/data/api.txt`` so that moving code between
modules cannot silently break users.  After an intended API change, regenerate with
``python tests/_api_snapshot.py --update`` and review the diff.
"""

from __future__ import annotations

import dataclasses
import enum
import importlib
import inspect
import sys
from pathlib import Path

PUBLIC_MODULES = (
    "urdfkit",
    "urdfkit.model",
    "urdfkit.edit",
    "urdfkit.parse",
    "urdfkit.write",
    "urdfkit.errors",
    "urdfkit.resolve",
    "urdfkit.kinematics",
    "urdfkit.tree",
    "urdfkit.se3",
    "urdfkit.dh",
    "urdfkit.plot",
    "urdfkit.testing",
    "urdfkit.diff",
    "urdfkit.mjcf",
)
SNAPSHOT = Path(__file__).resolve().parent / "data" / "api.txt"


def _sig(obj: object) -> str:
    try:
        return str(inspect.signature(obj))  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return "(...)"


def _describe_class(prefix: str, cls: type) -> list[str]:
    lines = [f"{prefix}: class({', '.join(b.__name__ for b in cls.__bases__)})"]
    if issubclass(cls, enum.Enum):
        lines += [f"{prefix}.{m.name} = {m.value!r}" for m in cls]
        return lines
    if dataclasses.is_dataclass(cls):
        for f in dataclasses.fields(cls):
            if f.name.startswith("_"):
                continue
            default = ("" if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
                       else " = ..." if f.default is dataclasses.MISSING else f" = {f.default!r}")
            lines.append(f"{prefix}.{f.name}: field {f.type}{default}")
    for name, member in sorted(vars(cls).items()):
        if name.startswith("_") and name not in ("__init__", "__call__"):
            continue
        if dataclasses.is_dataclass(cls) and name == "__init__":
            continue
        if isinstance(member, property):
            lines.append(f"{prefix}.{name}: property")
        elif isinstance(member, (staticmethod, classmethod)):
            lines.append(f"{prefix}.{name}{_sig(member.__func__)}: {type(member).__name__}")
        elif inspect.isfunction(member):
            lines.append(f"{prefix}.{name}{_sig(member)}")
    return lines


def snapshot() -> str:
    lines: list[str] = []
    for modname in PUBLIC_MODULES:
        mod = importlib.import_module(modname)
        names = sorted(getattr(mod, "__all__", ()))
        lines.append(f"module {modname}: {len(names)} public names")
        for name in names:
            obj = getattr(mod, name)
            prefix = f"{modname}.{name}"
            if inspect.isclass(obj):
                lines += _describe_class(prefix, obj)
            elif callable(obj):
                lines.append(f"{prefix}{_sig(obj)}")
            elif inspect.ismodule(obj):
                lines.append(f"{prefix}: module")
            else:
                lines.append(f"{prefix}: {type(obj).__name__}")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    text = snapshot()
    if "--update" in sys.argv:
        SNAPSHOT.write_text(text, encoding="utf-8")
        print(f"wrote {SNAPSHOT} ({text.count(chr(10))} lines)")
    else:
        sys.stdout.write(text)
