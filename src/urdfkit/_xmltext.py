"""Characters XML 1.0 can hold: the check every writer runs on its final text.

XML 1.0 (section 2.2) allows tab, newline, carriage return, U+0020..U+D7FF,
U+E000..U+FFFD and U+10000..U+10FFFF, and nothing else, not even as a character
reference.  A name or text with another character (a control character, U+FFFE,
U+FFFF, a lone surrogate) cannot be written as XML that a parser reads, so the writer
refuses it before anything is written, instead of emitting a document that its own
reader rejects.
"""

from __future__ import annotations

import re

from .errors import XML_CHAR, BadArgumentError

__all__ = ["check_xml_chars", "first_bad_xml_char"]

_BAD = re.compile("[^\t\n\r\u0020-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]")


def first_bad_xml_char(text: str) -> int | None:
    """The index of the first character of ``text`` XML 1.0 cannot hold, or None."""
    m = _BAD.search(text)
    return None if m is None else m.start()


def check_xml_chars(text: str, what: str = "the document") -> None:
    """Raise [`BadArgumentError`][urdfkit.errors.BadArgumentError] (``xml-char``) when
    ``text`` holds a character XML 1.0 cannot hold, naming it, its line in ``text`` and
    that line's content."""
    at = first_bad_xml_char(text)
    if at is None:
        return
    line_no = text.count("\n", 0, at) + 1
    start = text.rfind("\n", 0, at) + 1
    end = text.find("\n", at)
    line = text[start:end if end >= 0 else len(text)].strip()
    shown = ascii(line if len(line) <= 120 else line[:117] + "...")
    raise BadArgumentError(
        f"{what} cannot be written as XML: character U+{ord(text[at]):04X} at line "
        f"{line_no} ({shown}) is not allowed in XML 1.0 (control characters other than "
        "tab and newline, U+FFFE, U+FFFF and lone surrogates are not); rename it or remove "
        "it", code=XML_CHAR)
