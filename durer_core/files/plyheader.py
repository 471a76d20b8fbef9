"""The PLY header: a table of per-keyword handlers, then one validation step.

    ply                              the first line; its ending (LF, CRLF or a bare
    format ascii 1.0                 CR) is the ending of every header line
    element vertex 8                 elements in any order, each once
    property float x                 scalars of the types in TYPES, or
    property list uchar int vertex_indices      lists
    end_header

A line that starts with no keyword (old Blender exporters wrote "Created by
Blender3D 247 ..." without `comment`) is skipped with a note, unless the header then
lacks what it needs, or property lines follow it: then it was most likely a
misspelt keyword ("elment vertex 8"), and its line is the error.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import NoReturn

import numpy as np

from . import common as c
from .errors import ModelFormatError

TYPES = {"char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1",
         "short": "i2", "int16": "i2", "ushort": "u2", "uint16": "u2",
         "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
         "float": "f4", "float32": "f4", "double": "f8", "float64": "f8"}
FACE_LISTS = ("vertex_indices", "vertex_index")
_FORMATS = {b"ascii": None, b"binary_little_endian": "<", b"binary_big_endian": ">"}
_END = {b"\n": re.compile(rb"(?m)^end_header[ \t]*\r?(?:\n|\Z)"),
        b"\r\n": re.compile(rb"(?m)^end_header[ \t]*\r?(?:\n|\Z)"),
        b"\r": re.compile(rb"\rend_header[ \t]*(?:\r|\Z)")}


@dataclass
class Prop:
    name: str
    code: str                       # numpy type code of the value (of each item, for lists)
    count_code: str | None = None   # lists only: the type of the length


@dataclass
class Element:
    name: str
    count: int
    line: int
    props: list[Prop] = field(default_factory=list)

    def prop(self, *names: str) -> tuple[int, Prop] | tuple[None, None]:
        """(index, Prop) of the first property with one of `names`, or (None, None)."""
        for i, p in enumerate(self.props):
            if p.name in names:
                return i, p
        return None, None


@dataclass
class Header:
    endian: str | None              # None for ASCII, else "<" or ">"
    elements: list[Element]
    body: int                       # offset of the first byte after end_header's line
    lines: int                      # number of lines up to and including end_header
    skipped: list[tuple[int, str]]  # (line, note) for each unknown line skipped


def read_header(data: bytes, path: str) -> Header:
    """The validated header of `data`; ModelFormatError naming the line otherwise."""
    eol = next((e for e in (b"\r\n", b"\n", b"\r") if data.startswith(b"ply" + e)), None)
    if eol is None:
        raise ModelFormatError(path, 1, "the file does not start with 'ply' (expected a PLY header)")
    end = _END[eol].search(data)
    if end is None:
        raise ModelFormatError(path, None, "the header has no 'end_header' line")
    head = c.as_text(data[:end.start()]).split(b"\n")
    reader = _Lines(path)
    for k, raw in enumerate(head[1:], start=2):
        reader.line(k, raw)
    end_line = len(head)             # head ends with the (empty) start of that line
    reader.validate(end_line)
    body = end.end()
    lines = c.as_text(data[:body]).count(b"\n")
    return Header(reader.endian, reader.elements, body, lines, reader.skipped)


class _Lines:
    """The header line by line: HANDLERS says what each keyword does."""

    def __init__(self, path: str) -> None:
        self.path = path
        self.endian: str | None = None
        self.fmt_seen = False
        self.elements: list[Element] = []
        self.names: set[str] = set()      # of the elements, so a second is found at once
        self.skipped: list[tuple[int, str]] = []
        self.unknown: list[tuple[int, str]] = []                # (line, error) of each
        self.unknown_before: tuple[int, str] | None = None   # since the last keyword line

    def fail(self, k: int, what: str) -> NoReturn:
        raise ModelFormatError(self.path, k, what)

    def line(self, k: int, raw: bytes) -> None:
        # No keyword takes more than 5 words: a sixth piece (the rest of the line,
        # unsplit) is enough to refuse a line, and a long comment is never split up.
        toks = raw.split(None, 5)
        if not toks:
            return
        handler = HANDLERS.get(toks[0])
        if handler is None:
            self._unknown(k, raw)
        else:
            handler(self, k, toks)

    def _comment(self, k: int, toks: list[bytes]) -> None:
        pass

    def _format(self, k: int, toks: list[bytes]) -> None:
        if len(toks) != 3 or toks[1] not in _FORMATS:
            self.fail(k, "bad format line (expected 'format ascii 1.0', 'format "
                         "binary_little_endian 1.0' or 'format binary_big_endian 1.0')")
        self.endian, self.fmt_seen = _FORMATS[toks[1]], True
        self.unknown_before = None

    def _element(self, k: int, toks: list[bytes]) -> None:
        n = c.parse_int(toks[2]) if len(toks) == 3 else None
        if n is None or n < 0:
            self.fail(k, "bad element line (expected 'element <name> <count>')")
        name = toks[1].decode("utf-8", "replace")
        if name in self.names:
            self.fail(k, f"a second element '{name}' (expected each element once)")
        self.names.add(name)
        self.elements.append(Element(name, n, k))
        self.unknown_before = None

    def _property(self, k: int, toks: list[bytes]) -> None:
        if self.unknown_before is not None:
            # the properties would go to the element before it: not a guess to make
            self.fail(*self.unknown_before)
        if not self.elements:
            self.fail(k, "a property before any element (expected 'element <name> <count>' first)")
        words = [t.decode("ascii", "replace") for t in toks]
        if len(toks) == 5 and toks[1] == b"list":
            cnt, item = TYPES.get(words[2]), TYPES.get(words[3])
            if cnt is None or item is None or cnt[0] == "f":
                self.fail(k, f"bad list property (expected 'property list <integer type> <type> "
                             f"<name>' with types from {', '.join(TYPES)})")
            self.elements[-1].props.append(Prop(toks[4].decode("utf-8", "replace"), item, cnt))
        elif len(toks) == 3 and words[1] in TYPES:
            self.elements[-1].props.append(Prop(toks[2].decode("utf-8", "replace"), TYPES[words[1]]))
        else:
            self.fail(k, f"bad property line (expected 'property <type> <name>' with a type from "
                         f"{', '.join(TYPES)}, or 'property list ...')")

    def _unknown(self, k: int, raw: bytes) -> None:
        shown = c.show(raw.strip())
        self.unknown_before = (k, f"unknown header line {shown} (expected format, element, "
                                  f"property, comment or end_header)")
        self.unknown.append(self.unknown_before)
        self.skipped.append((k, f"the header line {shown} starts with no keyword: skipped, "
                                f"as a comment would be"))

    def validate(self, end_line: int) -> None:
        """What the header must hold: a format, a vertex element with x, y and z, and
        the properties of the faces and edges; each element some property."""
        first_unknown = self.unknown[0] if self.unknown else None
        if not self.fmt_seen:
            self.fail(*(first_unknown or (end_line, "the header has no 'format' line")))
        vertex = next((e for e in self.elements if e.name == "vertex"), None)
        if vertex is None or vertex.count == 0:
            if vertex is None and first_unknown:
                self.fail(*first_unknown)
            self.fail(vertex.line if vertex else end_line,
                      "no vertices (expected 'element vertex <count>' with a count above 0)")
        for axis in "xyz":
            _, p = vertex.prop(axis)
            if p is None or p.count_code:
                self.fail(vertex.line, f"the vertex element has no scalar '{axis}' property "
                                       f"(expected x, y and z)")
        for e in self.elements:
            if not e.props:
                self.fail(e.line, f"element {e.name} has no properties "
                                  f"(expected 'property ...' lines after it)")
            if e.name == "face":
                _, p = e.prop(*FACE_LISTS)
                if p is None or not p.count_code:
                    self.fail(e.line, "the face element has no list property "
                                      "'vertex_indices' (or 'vertex_index')")
            elif e.name == "edge":
                for n in ("vertex1", "vertex2"):
                    _, p = e.prop(n)
                    if p is None or p.count_code:
                        self.fail(e.line, f"the edge element has no scalar property '{n}'")


HANDLERS = {b"format": _Lines._format, b"element": _Lines._element,
            b"property": _Lines._property, b"comment": _Lines._comment,
            b"obj_info": _Lines._comment}


def check_counts(room: int, unit: str, endian: str | None, elements: list[Element],
                 path: str) -> None:
    """Refuse, before reading anything, counts that the rest of the file cannot hold:
    a binary row needs at least its scalars and list lengths, an ASCII row a line."""
    need = 0
    for e in elements:
        per_row = 1 if endian is None else sum(
            np.dtype(p.count_code or p.code).itemsize for p in e.props)
        need += e.count * per_row
        if need > room:
            raise ModelFormatError(path, e.line, f"element {e.name} {e.count} claims more rows than "
                                                 f"the file can hold ({room} {unit} after the header)")
