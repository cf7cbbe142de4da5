"""`SourceDoc`: the text a robot was read from, for format-preserving writing."""

from __future__ import annotations

from typing import Any

__all__ = ["SourceDoc"]


class SourceDoc:
    """The text a [`Robot`][urdfkit.model.Robot] was parsed from and the top-level objects the
    parser built from it (kept by identity).

    The writer compares a robot's elements with these, object by object, and copies the
    text of every element that is still the parsed object (or equal to it); only what
    changed is written anew.  Parsing only keeps a reference to text it already holds, so
    this costs nothing at load time; element spans are found when writing.  ``top`` is
    (materials, links, joints, transmissions, extras, layout, robot head fields).
    """

    __slots__ = ("data", "parsed", "top")

    def __init__(self, data: str | bytes, top: tuple[Any, ...]) -> None:
        self.data = data
        self.top = top
        self.parsed: Any = None  # the writer's tokenized text, filled on first use

    def __reduce__(self) -> tuple[type[SourceDoc], tuple[str | bytes, tuple[Any, ...]]]:
        return (SourceDoc, (self.data, self.top))  # not the tokenized cache

    def __copy__(self) -> SourceDoc:
        return self

    def __deepcopy__(self, memo: dict[int, object]) -> SourceDoc:
        return self

    def __repr__(self) -> str:
        return f"SourceDoc({len(self.data)} {'chars' if isinstance(self.data, str) else 'bytes'})"
