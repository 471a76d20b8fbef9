"""The book's tagged format (CGPP 3e section 3.5), read and written.

    # Cube model by jfh          '#' starts a comment anywhere on a line
    name: cube                   optional
    nVerts: 8                    optional; checked against the table
    vertTable:
    0   -0.5  -0.5  2.5          index x y z; indices 0, 1, 2, ... in order
    nEdges: 12                   optional
    edgeTable:
    0   0  1                     index vertex vertex
    nFaces: 6                    optional
    faceTable:
    0   0 1 2 3                  index, then 3 or more vertices, counter-clockwise

Edges are exactly the edgeTable and faces exactly the faceTable.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Iterator
from typing import NoReturn

import numpy as np
from numpy.typing import ArrayLike

from ..model import Model
from . import common as c
from .errors import ModelFormatError

TABLES = {"vertTable": "vertices", "edgeTable": "edges", "faceTable": "faces"}
COUNTS = {"nVerts": "vertTable", "nEdges": "edgeTable", "nFaces": "faceTable"}
TAGS = ("name", "nVerts", "vertTable", "nEdges", "edgeTable", "nFaces", "faceTable")

# A tag is a word and a colon at the start of a line; rows start with a digit.
_TAG_LINE = re.compile(rb"\n[ \t\r\x0b\x0c]*([A-Za-z_][A-Za-z0-9_]*)[ \t\r\x0b\x0c]*:([^\n]*)")
# A vertTable row whose first token is not plain digits ("1.0", "1e0", "-0").
_INDEX_NOT_DIGITS = re.compile(rb"\n[ \t\r\x0b\x0c]*[0-9]*[^0-9 \t\r\x0b\x0c\n]")
_NAME_ESCAPE = re.compile(r"\\(\\|x[0-9a-fA-F]{2}|u[0-9a-fA-F]{4}|U[0-9a-fA-F]{8})")


class _Table:
    """One parsed table.  rows: (n, k) array (vertices float64, edges int64) or a
    list of (k,) int64 faces; lines: (n,) 1-based line of each row."""

    def __init__(self, rows: np.ndarray | list[np.ndarray] | c.FaceRuns, lines: ArrayLike,
                 tag_line: int) -> None:
        self.rows, self.lines, self.tag_line = rows, np.asarray(lines, np.int64), tag_line

    def span(self) -> str:
        if len(self.lines) == 0:
            return f"the table on line {self.tag_line}"
        return f"lines {self.lines[0]}\u2013{self.lines[-1]}"


def parse(data: bytes, path: str, reading: c.Reading | None = None) -> tuple:
    """(vertices (n, 3) float64, edges (m, 2) int64, faces FaceRuns or a list of (k,)
    int64 arrays, name): the tables exactly as the file gives them."""
    reading = reading or c.Reading(path, len(data))
    text = c.strip_comments(c.as_text(data))
    book = _Book(path, c.last_line(text), reading)
    sections = _sections(text)
    _blank_or_fail(text[:sections[0][3] if sections else len(text)], 1, path)
    for line, tag, value, start, body in sections:
        reading.step(start)
        book.take(line, tag, value, body)
    return book.result()


def _sections(text: bytes) -> list[tuple[int, str, bytes, int, bytes]]:
    """(line, tag, value after the colon, offset of the line, body up to the next tag)
    for each tag line, in order."""
    # Offsets in b"\n" + text are one more than in text: a match's start is the
    # offset in text of its line, its end that of the newline ending it.
    matches = list(_TAG_LINE.finditer(b"\n" + text))
    bounds = [m.start() for m in matches[1:]] + [len(text)] if matches else []
    out, line, pos = [], 1, 0
    for m, end in zip(matches, bounds, strict=True):
        line += text.count(b"\n", pos, m.start())
        pos = m.start()
        body = text[m.end():end] if m.end() <= end else b""
        out.append((line, m.group(1).decode("ascii"), m.group(2).strip(c.WHITESPACE),
                    m.start(), body))
    return out


class _Book:
    """The tags read so far, each checked as it comes; result() checks the whole."""

    def __init__(self, path: str, total_lines: int, reading: c.Reading) -> None:
        self.path, self.total_lines, self.reading = path, total_lines, reading
        self.tables: dict[str, _Table] = {}
        self.counts: dict[str, tuple[int, int]] = {}     # tag -> (value, line)
        self.seen: dict[str, int] = {}
        self.name = ""
        self.n_vertices: int | None = None

    def fail(self, line: int, reason: str) -> NoReturn:
        raise ModelFormatError(self.path, line, reason)

    def take(self, line: int, tag: str, value: bytes, body: bytes) -> None:
        if tag not in TAGS:
            self.fail(line, _unknown_tag(tag))
        if tag in self.seen:
            self.fail(line, f"a second '{tag}:' (the first is on line {self.seen[tag]}; "
                            f"expected each tag once)")
        self.seen[tag] = line
        if tag == "name":
            self.name = _name(value, self.path, line)
            _blank_or_fail(body, line + 1, self.path)
        elif tag in COUNTS:
            self.counts[tag] = (_count(tag, value, self.total_lines, self.path, line), line)
            _blank_or_fail(body, line + 1, self.path)
        else:
            self._table(line, tag, value, body)

    def _table(self, line: int, tag: str, value: bytes, body: bytes) -> None:
        if value:
            self.fail(line, f"unexpected {c.show(value)} after '{tag}:' "
                            f"(expected the rows to start on the next line)")
        if tag != "vertTable" and self.n_vertices is None:
            self.fail(line, f"'{tag}:' comes before the vertTable: (expected the vertices "
                            f"first, so that the {TABLES[tag]} can name them)")
        reader = {"vertTable": _vertices, "edgeTable": _edges, "faceTable": _faces}[tag]
        # the vertTable's reader takes no count; the others come after it (checked above)
        n = 0 if self.n_vertices is None else self.n_vertices
        self.tables[tag] = reader(body, line + 1, line, n, self.path, self.reading)
        if tag == "vertTable":
            self.n_vertices = len(self.tables[tag].rows)
            if self.n_vertices == 0:
                self.fail(line, "the vertTable is empty: no vertices "
                                "(expected rows 'index x y z' below it)")

    def result(self) -> tuple:
        if "vertTable" not in self.tables:
            self.fail(self.total_lines, "the file has no vertTable: (expected a line "
                                        "'vertTable:' followed by rows 'index x y z')")
        for tag, (value, line) in self.counts.items():
            table = self.tables.get(COUNTS[tag])
            have = 0 if table is None else len(table.rows)
            if value != have:
                where = (f"there is no {COUNTS[tag]}:" if table is None
                         else f"the {COUNTS[tag]} ({table.span()}) has {have} rows")
                self.fail(line, f"{tag}: {value}, but {where} (expected the two to agree)")
        t = self.tables
        edges = t["edgeTable"].rows if "edgeTable" in t else np.zeros((0, 2), np.int64)
        faces = t["faceTable"].rows if "faceTable" in t else []
        return t["vertTable"].rows, edges, faces, self.name


# -- tags ---------------------------------------------------------------------------
def _unknown_tag(tag: str) -> str:
    if len(tag) > 40:               # difflib takes time in the length; no tag is so long
        return f"unknown tag '{tag[:37]}...:' (tags are case-sensitive: {', '.join(t + ':' for t in TAGS)})"
    close = difflib.get_close_matches(tag, TAGS, n=1)
    if not close:
        close = [t for t in TAGS if t.lower() == tag.lower()]
    hint = f"did you mean '{close[0]}:'? " if close else ""
    return f"unknown tag '{tag}:' ({hint}tags are case-sensitive: {', '.join(t + ':' for t in TAGS)})"


def _name(value: bytes, path: str, line: int) -> str:
    try:
        s = value.decode("utf-8")
    except UnicodeDecodeError:
        raise ModelFormatError(path, line, f"the name {c.show(value)} is not valid UTF-8 "
                                           f"(expected UTF-8 text)") from None
    return unescape_name(s)


def _count(tag: str, value: bytes, total_lines: int, path: str, line: int) -> int:
    n = c.parse_int(value)
    if n is None or n < 0:
        raise ModelFormatError(path, line, f"{tag}: {c.show(value)} is not a count "
                                           f"(expected a whole number like 8)")
    # Each row needs a line of its own: a larger count cannot be right, and checking
    # it here means nothing is ever sized by it.
    if n > total_lines:
        raise ModelFormatError(path, line, f"{tag}: {n} claims more rows than the whole file "
                                           f"has lines ({total_lines})")
    return n


def _blank_or_fail(body: bytes, first_line: int, path: str) -> None:
    """Text that belongs to no table must be blank."""
    stripped = body.lstrip(c.WHITESPACE)
    if not stripped:
        return
    line = first_line + body.count(b"\n", 0, len(body) - len(stripped))
    row = stripped.split(b"\n", 1)[0].strip(c.WHITESPACE)
    token = c.first_token(row)
    assert token is not None        # row starts with the first non-blank byte of body
    word = token.decode("utf-8", "replace")
    if word in TAGS:
        raise ModelFormatError(path, line, f"'{word}' needs a colon (expected '{word}:')")
    raise ModelFormatError(path, line, f"the row {c.show(row)} is outside any table "
                                       f"(expected it below a vertTable:, edgeTable: or faceTable: line)")


def _word_check(toks: list[bytes], lineno: int, path: str, table: str, expected: int) -> None:
    """A table row that starts with a word is most likely a tag without its colon,
    a misspelt tag or stray text."""
    word = toks[0].decode("utf-8", "replace")
    if word in TAGS:
        raise ModelFormatError(path, lineno, f"'{word}' needs a colon (expected '{word}:')")
    if toks[0][:1].isalpha() and c.parse_float(toks[0]) is None:
        raise ModelFormatError(path, lineno, f"{c.show(toks[0])} is neither a row of the {table} "
                                             f"nor a known tag (expected row {expected}, or a "
                                             f"tag such as 'edgeTable:')")


def _index(tok: bytes, expected: int, lineno: int, path: str, table: str) -> None:
    i = c.parse_int(tok)
    if i is None:
        raise ModelFormatError(path, lineno, f"the {table} row index {c.show(tok)} is not a whole "
                                             f"number (expected {expected})")
    if i != expected:
        raise ModelFormatError(path, lineno,
                               f"the {table} row index {i} is out of order "
                               f"(expected {expected}: rows are numbered 0, 1, 2, ... in order)")


def _vertex_ref(tok: bytes, n: int, lineno: int, path: str, what: str) -> int:
    v = c.parse_int(tok)
    if v is None:
        raise ModelFormatError(path, lineno, f"{what} names vertex {c.show(tok)}, which is not a "
                                             f"whole number (expected an index 0\u2013{n - 1})")
    if not 0 <= v < n:
        raise ModelFormatError(path, lineno, f"{what} names vertex {v}, but the vertTable has "
                                             f"{c.vertex_span(n)}")
    return v


# -- tables: a fast path over regular rows, then the line-by-line definition -------
def _rows(body: bytes, first_line: int, path: str, table: str, reading: c.Reading
          ) -> Iterator[tuple[int, list[bytes], c.LongRow | None]]:
    """(line number, tokens, long row) of each non-blank row of a table's body, after
    checking it does not start with a word (a tag without its colon, or stray text).
    A row longer than LONG_LINE comes as a LongRow past its first token, which is
    then the only one in tokens; other rows come with None."""
    j = 0
    for k, raw in enumerate(body.split(b"\n")):
        long = len(raw) > c.LONG_LINE
        if long:
            first = c.first_token(raw)
            toks = [first] if first else []
        else:
            toks = raw.split()
        if toks:
            _word_check(toks, first_line + k, path, table, j)
            row = None
            if long:
                row = c.LongRow(raw, reading)
                row.next()
            yield first_line + k, toks, row
            j += 1
            reading.row(j)


def _all_tokens(toks: list[bytes], row: c.LongRow | None, expected: int
                ) -> tuple[list[bytes] | None, int]:
    """The row's tokens, when it has `expected` of them; else just their number."""
    if row is None:
        return toks, len(toks)
    n = 1 + row.count(expected)          # a longer row needs no exact count: it is wrong
    if n == expected:
        return toks + row.line[row.pos:].split(), n
    return None, n if n < expected else 1 + row.count()


def _vertices(body: bytes, first_line: int, tag_line: int, _n: int, path: str,
              reading: c.Reading) -> _Table:
    fast = c.fast_float_rows(body)
    if fast is not None and not _INDEX_NOT_DIGITS.search(b"\n" + body):
        vals, counts = fast
        if ((counts == 0) | (counts == 4)).all():
            grid = vals.reshape(-1, 4)
            coords = grid[:, 1:]
            if (np.array_equal(grid[:, 0], np.arange(len(grid)))
                    and np.isfinite(coords).all() and (np.abs(coords) <= c.MAX_COORDINATE).all()):
                return _Table(np.ascontiguousarray(coords), first_line + np.flatnonzero(counts), tag_line)
    rows: list[list[float | None]] = []
    lines: list[int] = []
    for lineno, toks, long in _rows(body, first_line, path, "vertTable", reading):
        full, fields = _all_tokens(toks, long, 4)
        if fields != 4 or full is None:      # None: only when the count is off
            raise ModelFormatError(path, lineno, f"a vertTable row has {c.count(fields, 'fields')} "
                                                 f"(expected 4: index x y z)")
        toks = full
        _index(toks[0], len(rows), lineno, path, "vertTable")
        xyz = []
        for axis, tok in zip("xyz", toks[1:], strict=True):
            x, err = c.float_field(tok, f"vertex {len(rows)}: {axis}")
            if err:
                raise ModelFormatError(path, lineno, err)
            xyz.append(x)
        rows.append(xyz)
        lines.append(lineno)
    return _Table(np.array(rows, dtype=np.float64).reshape(-1, 3), lines, tag_line)


def _edges(body: bytes, first_line: int, tag_line: int, n: int, path: str,
           reading: c.Reading) -> _Table:
    fast = c.fast_int_rows(body)
    if fast is not None:
        vals, counts = fast
        if ((counts == 0) | (counts == 3)).all():
            grid = vals.reshape(-1, 3)
            e = grid[:, 1:]
            if (np.array_equal(grid[:, 0], np.arange(len(grid)))
                    and ((e >= 0) & (e < n)).all() and (e[:, 0] != e[:, 1]).all()):
                return _Table(np.ascontiguousarray(e), first_line + np.flatnonzero(counts), tag_line)
    rows: list[tuple[int, int]] = []
    lines: list[int] = []
    for lineno, toks, long in _rows(body, first_line, path, "edgeTable", reading):
        full, fields = _all_tokens(toks, long, 3)
        if fields != 3 or full is None:      # None: only when the count is off
            raise ModelFormatError(path, lineno, f"an edgeTable row has {c.count(fields, 'fields')} "
                                                 f"(expected 3: index vertex vertex)")
        toks = full
        j = len(rows)
        _index(toks[0], j, lineno, path, "edgeTable")
        a = _vertex_ref(toks[1], n, lineno, path, f"edge {j}")
        b = _vertex_ref(toks[2], n, lineno, path, f"edge {j}")
        if a == b:
            raise ModelFormatError(path, lineno, f"edge {j} joins vertex {a} to itself "
                                                 f"(expected two different vertices)")
        rows.append((a, b))
        lines.append(lineno)
    return _Table(np.array(rows, dtype=np.int64).reshape(-1, 2), lines, tag_line)


def _faces(body: bytes, first_line: int, tag_line: int, n: int, path: str,
           reading: c.Reading) -> _Table:
    fast = c.fast_int_rows(body)
    if fast is not None:
        vals, counts = fast
        if ((counts == 0) | (counts >= 4)).all():
            used = counts[counts > 0]
            starts = c.row_starts(used)
            keep = np.ones(len(vals), dtype=bool)
            keep[starts] = False
            refs = vals[keep]
            if (np.array_equal(vals[starts], np.arange(len(used)))
                    and ((refs >= 0) & (refs < n)).all()):
                return _Table(c.split_faces(refs, used - 1), first_line + np.flatnonzero(counts),
                              tag_line)
    rows: list[np.ndarray] = []
    lines: list[int] = []
    for lineno, toks, long in _rows(body, first_line, path, "faceTable", reading):
        j = len(rows)
        _index(toks[0], j, lineno, path, "faceTable")
        listed = len(toks) - 1 if long is None else long.count(3)
        if listed < 3:
            raise ModelFormatError(path, lineno, f"face {j} lists {c.count(listed, 'vertices')} "
                                                 f"(expected at least 3 after the index)")
        if long is None:
            rows.append(np.array([_vertex_ref(t, n, lineno, path, f"face {j}") for t in toks[1:]],
                                 dtype=np.int64))
        else:
            def check(t: bytes, j: int = j, lineno: int = lineno) -> int:
                return _vertex_ref(t, n, lineno, path, f"face {j}")
            refs = long.ints(None, check, lambda v: (v, (v >= 0) & (v < n)), dtype=c.index_dtype(n))
            rows.append(refs.astype(np.int64))
        lines.append(lineno)
    return _Table(rows, lines, tag_line)


# -- writing ------------------------------------------------------------------------
def escape_name(name: str) -> str:
    """The name on one line with no '#': backslash, '#', unprintable characters and
    spaces at either end become \\\\, \\xNN, \\uNNNN or \\UNNNNNNNN."""
    out = []
    last = len(name) - 1
    for i, ch in enumerate(name):
        o = ord(ch)
        if ch == "\\":
            out.append("\\\\")
        elif ch == "#" or not ch.isprintable() or (ch.isspace() and i in (0, last)):
            out.append(f"\\x{o:02x}" if o < 0x100 else f"\\u{o:04x}" if o < 0x10000 else f"\\U{o:08x}")
        else:
            out.append(ch)
    return "".join(out)


def unescape_name(s: str) -> str:
    """Inverse of escape_name; a backslash not starting one of its escapes is kept."""
    def sub(m: re.Match[str]) -> str:
        e = m.group(1)
        if e == "\\":
            return "\\"
        o = int(e[1:], 16)
        return chr(o) if o <= 0x10FFFF else m.group(0)
    return _NAME_ESCAPE.sub(sub, s)


def write(model: Model) -> bytes:
    """The model in the tagged format; floats as repr, so they read back bit for bit."""
    out = ["# Duerer model file (CGPP 3e section 3.5 tagged format)"]
    if model.name:
        out.append(f"name: {escape_name(model.name)}")
    out.append(f"nVerts: {len(model.vertices)}")
    out.append("vertTable:")
    out.extend(f"{i} {x!r} {y!r} {z!r}" for i, (x, y, z) in enumerate(model.vertices.tolist()))
    out.append(f"nEdges: {len(model.edges)}")
    out.append("edgeTable:")
    out.extend(f"{i} {a} {b}" for i, (a, b) in enumerate(model.edges.tolist()))
    if model.faces:
        out.append(f"nFaces: {len(model.faces)}")
        out.append("faceTable:")
        out.extend(f"{i} " + " ".join(map(str, f.tolist())) for i, f in enumerate(model.faces))
    return ("\n".join(out) + "\n").encode("utf-8")
