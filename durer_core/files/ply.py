"""PLY (Stanford polygon files), ASCII and binary of either byte order.

A small reader of our own: plyfile is GPL-licensed and meshio calls sys.exit on
bad input, and we need errors that name the line.  Read: element `vertex`
(x, y, z), `face` (list `vertex_indices` or `vertex_index`) and `edge` (`vertex1`,
`vertex2`).  Every other property (normals, colours, uv, custom) and element is
stepped over without being interpreted, so an odd value there is harmless.
"""

from __future__ import annotations

import struct
from collections.abc import Callable
from typing import Any, NoReturn

import numpy as np

from . import common as c
from .errors import ModelFormatError
from .plyheader import FACE_LISTS as _FACE_LISTS
from .plyheader import Element, check_counts, read_header

#: a binary element's property: a scalar's (count,) values, a list's (flat (t,) items,
#: (count,) sizes)
Column = np.ndarray | tuple[np.ndarray, np.ndarray]
#: fail_row(row, message): raise the message for that row of an element
FailRow = Callable[[int, str], NoReturn]
#: a face element, read: given the vertex count, its checked (indices (t,), sizes (f,))
FaceResolver = Callable[[int], tuple[np.ndarray, np.ndarray]]
#: an edge element, read: given the vertex count, its checked (m, 2) vertex pairs
EdgeResolver = Callable[[int], np.ndarray]
#: how an ASCII row's token is read: convert(token, line index, row, element[, name]),
#: a float or an int
Convert = Callable[..., Any]


def parse(data: bytes, path: str, reading: c.Reading | None = None) -> tuple:
    """(vertices (n, 3) float64, edges (m, 2) int64, faces FaceRuns, "").

    Elements come in any order: faces and edges are checked against the vertices once
    every element has been read."""
    reading = reading or c.Reading(path, len(data))
    if data.startswith(c.BOM):
        data = data[len(c.BOM):]
    head = read_header(data, path)
    reader: _AsciiBody | _BinaryBody
    if head.endian is None:
        reader = _AsciiBody(c.as_text(data[head.body:]), head.body, head.lines, path, reading)
        check_counts(reader.room(), "lines", None, head.elements, path)
    else:
        reader = _BinaryBody(data, head.body, head.endian, path, reading)
        check_counts(len(data) - head.body, "bytes", head.endian, head.elements, path)
    for line, note in head.skipped:
        reading.note(line, note)
    vertices = None
    faces: list[FaceResolver] = []
    edges: list[EdgeResolver] = []
    for el in head.elements:
        reading.step(reader.offset())
        if el.name == "vertex":
            vertices = reader.vertices(el)
        elif el.name == "face":
            faces.append(reader.faces(el))
        elif el.name == "edge":
            edges.append(reader.edges(el))
        else:
            reader.skip(el)
    reader.finish()
    return _resolved(vertices, faces, edges, [el.name for el in head.elements])


def _resolved(vertices: np.ndarray | None, faces: list[FaceResolver], edges: list[EdgeResolver],
              order: list[str]) -> tuple:
    """The model's arrays once every element is read: `faces` and `edges` hold, per
    element, a function of the vertex count that checks and returns its indices."""
    assert vertices is not None         # the header has a vertex element: read_header checks
    n = len(vertices)
    flats: list[np.ndarray] = []
    runs: list[np.ndarray] = []
    pairs: list[np.ndarray] = []
    face_els, edge_els = iter(faces), iter(edges)
    for name in order:                      # edges in the order of their elements
        if name == "face":
            f, s = next(face_els)(n)
            flats.append(f)
            runs.append(s)
            pairs.append(c.boundary_pairs(f, s))
        elif name == "edge":
            pairs.append(next(edge_els)(n))
    flat = np.concatenate(flats) if flats else np.zeros(0, np.int64)
    sizes = np.concatenate(runs) if runs else np.zeros(0, np.int64)
    allp = np.concatenate(pairs) if pairs else np.zeros((0, 2), np.int64)
    return vertices, c.union_edges(allp, n), c.split_faces(flat, sizes), ""


def _check_xyz(xyz: np.ndarray, fail_row: FailRow) -> None:
    bad = ~(np.isfinite(xyz).all(axis=1) & (np.abs(xyz) <= c.MAX_COORDINATE).all(axis=1))
    if bad.any():
        r = int(np.flatnonzero(bad)[0])
        fail_row(r, f"vertex {r} has the coordinates {tuple(xyz[r].tolist())} (expected finite "
                    f"numbers of magnitude at most {c.MAX_TEXT})")


def _check_refs(flat: np.ndarray, sizes: np.ndarray, n: int, el: str, fail_row: FailRow) -> None:
    """flat (t,) indices of rows of `sizes` (f,); fail_row(row, message) raises."""
    bad = (flat < 0) | (flat >= n)
    if bad.any():
        r = int(np.searchsorted(np.cumsum(sizes), np.flatnonzero(bad)[0], side="right"))
        v = int(flat[np.flatnonzero(bad)[0]])
        fail_row(r, f"{el} {r} names vertex {v}, but the vertex element has "
                    f"{c.vertex_span(n)}")


# -- binary -----------------------------------------------------------------------
class _BinaryBody:
    """The elements' rows packed one after the other, in the header's byte order."""

    def __init__(self, data: bytes, offset: int, endian: str, path: str, reading: c.Reading) -> None:
        self.data, self.off, self.e, self.path = data, offset, endian, path
        self.reading = reading

    def offset(self) -> int:
        return self.off

    def fail(self, what: str) -> NoReturn:
        raise ModelFormatError(self.path, None, what)

    def _rows(self, el: Element, wanted: list[int]) -> dict[int, Column]:
        """{property index: values} for the wanted properties of every row of el:
        scalars as (count,) arrays, lists as (flat (t,), sizes (count,))."""
        if all(p.count_code is None for p in el.props):
            dt = np.dtype([(f"p{i}", self.e + p.code) for i, p in enumerate(el.props)])
            arr = self._frombuffer(el, dt)
            return {i: arr[f"p{i}"] for i in wanted}
        got = self._uniform(el, wanted)
        return got if got is not None else self._row_by_row(el, wanted)

    def _frombuffer(self, el: Element, dt: np.dtype) -> np.ndarray:
        need = el.count * dt.itemsize
        if self.off + need > len(self.data):
            self.fail(f"the file ends inside element '{el.name}' (expected "
                      f"{c.count(el.count, 'rows')} of {dt.itemsize} bytes, {need} in all, "
                      f"but only {len(self.data) - self.off} remain)")
        arr = np.frombuffer(self.data, dt, el.count, self.off)
        self.off += need
        return arr

    def _uniform(self, el: Element, wanted: list[int]) -> dict[int, Column] | None:
        """Every list as long as in the first row (all triangles, say): one numpy read."""
        if el.count == 0:
            return {i: (np.zeros(0, np.int64), np.zeros(0, np.int64)) if p.count_code
                    else np.zeros(0) for i, p in enumerate(el.props) if i in wanted}
        fields, off = [], self.off
        for i, p in enumerate(el.props):
            if p.count_code:
                size = struct.calcsize(self.e + _sc(p.count_code))
                if off + size > len(self.data):
                    return None
                n = struct.unpack_from(self.e + _sc(p.count_code), self.data, off)[0]
                # A length past the end (0xFFFFFFFF, say) is left to _row_by_row, which
                # names the row; numpy would refuse so large a field with a ValueError.
                if n < 0 or off + size + n * np.dtype(p.code).itemsize > len(self.data):
                    return None
                fields += [(f"n{i}", self.e + p.count_code), (f"p{i}", self.e + p.code, (n,))]
                off += size + n * np.dtype(p.code).itemsize
            else:
                fields.append((f"p{i}", self.e + p.code))
                off += np.dtype(p.code).itemsize
        if off - self.off >= _MAX_ROW:
            return None
        dt = np.dtype(fields)
        if self.off + el.count * dt.itemsize > len(self.data):
            return None
        arr = np.frombuffer(self.data, dt, el.count, self.off)
        for i, p in enumerate(el.props):
            if p.count_code and (arr[f"n{i}"] != dt[f"p{i}"].shape[0]).any():
                return None
        self.off += el.count * dt.itemsize
        out: dict[int, Column] = {}
        for i in wanted:
            if el.props[i].count_code:
                v = arr[f"p{i}"]
                out[i] = (v.reshape(-1), np.full(el.count, v.shape[1] if v.ndim == 2 else 0, np.int64))
            else:
                out[i] = arr[f"p{i}"]
        return out

    def _row_by_row(self, el: Element, wanted: list[int]) -> dict[int, Column]:
        data, off = self.data, self.off
        vals: dict[int, list[np.ndarray]] = {i: [] for i in wanted}
        sizes: dict[int, list[int]] = {i: [] for i in wanted}
        for r in range(el.count):
            self.reading.row(r)
            for i, p in enumerate(el.props):
                if p.count_code:
                    fmt = self.e + _sc(p.count_code)
                    if off + struct.calcsize(fmt) > len(data):
                        self._short(el, r)
                    n = struct.unpack_from(fmt, data, off)[0]
                    off += struct.calcsize(fmt)
                    if n < 0:
                        self.fail(f"{el.name} {r}: a list of {n} items (expected a count of 0 or more)")
                    w = np.dtype(p.code).itemsize
                    if off + n * w > len(data):
                        self._short(el, r)
                    if i in wanted:
                        vals[i].append(np.frombuffer(data, self.e + p.code, n, off))
                        sizes[i].append(n)
                    off += n * w
                else:
                    w = np.dtype(p.code).itemsize
                    if off + w > len(data):
                        self._short(el, r)
                    if i in wanted:
                        vals[i].append(np.frombuffer(data, self.e + p.code, 1, off))
                    off += w
        self.off = off
        out: dict[int, Column] = {}
        for i in wanted:
            flat = np.concatenate(vals[i]) if vals[i] else np.zeros(0)
            out[i] = (flat, np.array(sizes[i], np.int64)) if el.props[i].count_code else flat
        return out

    def _short(self, el: Element, r: int) -> NoReturn:
        self.fail(f"the file ends inside {el.name} {r} (expected {el.count} {el.name} rows)")

    def _fail_row(self, el: Element) -> FailRow:
        def fail(r: int, what: str) -> NoReturn:
            self.fail(f"{what} (in the binary {el.name} data)")
        return fail

    def vertices(self, el: Element) -> np.ndarray:
        ix = [_index(el, a) for a in "xyz"]
        got = self._rows(el, ix)
        with np.errstate(invalid="ignore"):
            # a signalling NaN among float32 bits warns as it becomes a float64 NaN,
            # which _check_xyz then refuses
            xyz = np.stack([np.asarray(got[i], np.float64) for i in ix], axis=1)
        _check_xyz(xyz, self._fail_row(el))
        return xyz

    def faces(self, el: Element) -> FaceResolver:
        """A function of the vertex count: the checked (indices (t,), sizes (f,))."""
        i = _index(el, *_FACE_LISTS)
        flat, sizes = self._rows(el, [i])[i]
        return _faces_out(flat, sizes, el, self._fail_row(el))

    def edges(self, el: Element) -> EdgeResolver:
        """A function of the vertex count: the checked (m, 2) vertex pairs."""
        ix = [_index(el, "vertex1"), _index(el, "vertex2")]
        got = self._rows(el, ix)
        e = np.stack([np.asarray(got[i]) for i in ix], axis=1)
        return _edges_out(e, el, self._fail_row(el))

    def skip(self, el: Element) -> None:
        self._rows(el, [])

    def finish(self) -> None:
        pass        # bytes after the last element are padding some writers add


#: numpy refuses a structured type of this many bytes or more (its size is a C int).
_MAX_ROW = 1 << 31


def _flat(rows: list[list[int] | np.ndarray]) -> np.ndarray:
    """(t,) int64: the rows' items one after the other; rows are lists of ints, or
    arrays for long rows."""
    parts: list[np.ndarray] = []
    run: list[int] = []
    for row in rows:
        if isinstance(row, np.ndarray):
            parts += [np.array(run, np.int64), row.astype(np.int64)]
            run = []
        else:
            run += row
    parts.append(np.array(run, np.int64))
    return np.concatenate(parts)


def _sc(code: str) -> str:
    """struct format character for a numpy type code such as 'u1'."""
    return {"i1": "b", "u1": "B", "i2": "h", "u2": "H", "i4": "i", "u4": "I"}[code]


def _index(el: Element, *names: str) -> int:
    """The index of el's first property with one of `names`, which read_header has
    checked is there."""
    i, _ = el.prop(*names)
    assert i is not None
    return i


def _faces_out(flat: np.ndarray, sizes: np.ndarray, el: Element, fail_row: FailRow) -> FaceResolver:
    """Faces checked for what needs no vertex count; the rest when it is known."""
    sizes = np.asarray(sizes, np.int64)
    small = sizes < 3
    if small.any():
        r = int(np.flatnonzero(small)[0])
        fail_row(r, f"face {r} has {int(sizes[r])} vertices (expected at least 3)")
    flat = _as_int(flat, el, fail_row)

    def resolve(n: int) -> tuple[np.ndarray, np.ndarray]:
        _check_refs(flat, sizes, n, "face", fail_row)
        return flat, sizes
    return resolve


def _edges_out(e: np.ndarray, el: Element, fail_row: FailRow) -> EdgeResolver:
    e = _as_int(e, el, fail_row).reshape(-1, 2)

    def resolve(n: int) -> np.ndarray:
        _check_refs(e.reshape(-1), np.full(len(e), 2), n, "edge", fail_row)
        return e
    return resolve


def _as_int(a: np.ndarray, el: Element, fail_row: FailRow) -> np.ndarray:
    a = np.asarray(a)
    if a.dtype.kind == "f":
        # np.round only once all are finite: on a signalling NaN it warns
        if not np.isfinite(a).all() or (a != np.round(a)).any():
            fail_row(0, f"the {el.name} element holds a vertex index that is not a whole number")
        a = np.clip(a, -1, 2 ** 62)
    return a.astype(np.int64)


# -- ASCII ------------------------------------------------------------------------
class _AsciiBody:
    """One element row per line, as every PLY writer puts them."""

    def __init__(self, text: bytes, offset: int, header_lines: int, path: str,
                 reading: c.Reading) -> None:
        self.lines = text.split(b"\n")
        self.k = 0                      # next line to read
        self.first = header_lines + 1   # line number of self.lines[0]
        self.path, self.reading = path, reading
        self.start, self.size = offset, len(text)
        self.extra: list[int] = []      # index of each row with values beyond its properties

    def room(self) -> int:
        return len(self.lines)

    def offset(self) -> int:
        """About where in the file the next row is."""
        return self.start + self.size * self.k // max(len(self.lines), 1)

    def fail(self, k: int, what: str) -> NoReturn:
        raise ModelFormatError(self.path, self.first + k, what)

    def _next(self, el: Element, r: int) -> tuple[int, list[bytes] | c.LongRow]:
        """(index, tokens) of the next non-blank line; a LongRow for a long line."""
        while self.k < len(self.lines):
            line = self.lines[self.k]
            self.k += 1
            if len(line) > c.LONG_LINE:
                if not line.isspace():
                    return self.k - 1, c.LongRow(line, self.reading)
                continue
            toks = line.split()
            if toks:
                return self.k - 1, toks
        last = len(self.lines) - (1 if len(self.lines) > 1 and not self.lines[-1] else 0)
        self.fail(last - 1, f"the file ends after {r} of the {el.count} {el.name} rows "
                            f"(expected one line for each)")

    def _rows(self, el: Element, wanted: list[int], convert: Convert
              ) -> tuple[dict[int, list], list[int]]:
        """Per wanted property index: list of (line, tokens) of every row."""
        out: dict[int, list] = {i: [] for i in wanted}    # values, or lists of them
        lines: list[int] = []
        for r in range(el.count):
            self.reading.row(r)
            k, toks = self._next(el, r)
            lines.append(k)
            if isinstance(toks, c.LongRow):
                self._long(toks, el, r, k, wanted, convert, out)
                continue
            t = 0
            for i, p in enumerate(el.props):
                if t >= len(toks):
                    self.fail(k, f"{el.name} {r} ends after {len(toks)} values, before its "
                                 f"property '{p.name}' (expected a value for each of its "
                                 f"{len(el.props)} properties)")
                if p.count_code:
                    n = c.parse_int(toks[t])
                    if n is None or n < 0:
                        self.fail(k, f"{el.name} {r}: the list length {c.show(toks[t])} is not "
                                     f"a count (expected 0 or more)")
                    items = toks[t + 1:t + 1 + n]
                    if len(items) < n:
                        self.fail(k, f"{el.name} {r} says its list has {n} items but only "
                                     f"{len(items)} follow (expected {n})")
                    t += 1 + n
                    if i in wanted:
                        out[i].append([convert(x, k, r, el) for x in items])
                else:
                    if i in wanted:
                        out[i].append(convert(toks[t], k, r, el, p.name))
                    t += 1
            if t != len(toks):
                self.extra.append(k)    # VCG and MeshLab write such rows
        return out, lines

    def _long(self, row: c.LongRow, el: Element, r: int, k: int, wanted: list[int],
              convert: Convert, out: dict[int, list]) -> None:
        """_rows for one row on a line longer than LONG_LINE: the same checks in the
        same order, with a list's items read piece by piece (in bulk where they are
        plain integers) and kept in the narrowest type that holds them."""
        t = 0
        for i, p in enumerate(el.props):
            tok = row.next()
            if tok is None:
                self.fail(k, f"{el.name} {r} ends after {t} values, before its "
                             f"property '{p.name}' (expected a value for each of its "
                             f"{len(el.props)} properties)")
            if p.count_code:
                n = c.parse_int(tok)
                if n is None or n < 0:
                    self.fail(k, f"{el.name} {r}: the list length {c.show(tok)} is not "
                                 f"a count (expected 0 or more)")
                have = row.count(n) if i in wanted else row.skip(n)
                if have < n:
                    self.fail(k, f"{el.name} {r} says its list has {n} items but only "
                                 f"{have} follow (expected {n})")
                if i in wanted:
                    out[i].append(row.ints(n, lambda x: convert(x, k, r, el),
                                           lambda v: (v, np.ones(len(v), bool)), dtype=None))
                t += 1 + n
            else:
                if i in wanted:
                    out[i].append(convert(tok, k, r, el, p.name))
                t += 1
        if not row.blank():
            self.extra.append(k)

    def _float(self, tok: bytes, k: int, r: int, el: Element, axis: str = "x") -> float | None:
        x, err = c.float_field(tok, f"vertex {r}: {axis}")
        if err:
            self.fail(k, err)
        return x

    def _int(self, tok: bytes, k: int, r: int, el: Element, _name: str | None = None) -> int:
        v = c.parse_int(tok)
        if v is None:
            self.fail(k, f"{el.name} {r} names vertex {c.show(tok)}, which is not a whole number")
        return v

    def _fail_row(self, lines: list[int]) -> FailRow:
        def fail(r: int, what: str) -> NoReturn:
            self.fail(lines[r], what)
        return fail

    def vertices(self, el: Element) -> np.ndarray:
        ix = [_index(el, a) for a in "xyz"]
        start = self.k
        rows = self.lines[start:start + el.count]
        fast = None if max(map(len, rows), default=0) > c.LONG_LINE else \
            c.fast_float_rows(b"\n".join(rows))
        if fast is not None:
            vals, counts = fast
            if len(counts) == el.count and (counts == len(el.props)).all() \
                    and all(p.count_code is None for p in el.props):
                xyz = vals.reshape(el.count, -1)[:, ix]
                if np.isfinite(xyz).all() and (np.abs(xyz) <= c.MAX_COORDINATE).all():
                    self.k += el.count
                    return np.ascontiguousarray(xyz)
        got, _ = self._rows(el, ix, self._float)
        return np.array([got[i] for i in ix], dtype=np.float64).T.reshape(-1, 3)

    def faces(self, el: Element) -> FaceResolver:
        """A function of the vertex count: the checked (indices (t,), sizes (f,))."""
        i = _index(el, *_FACE_LISTS)
        got, lines = self._rows(el, [i], self._int)
        rows = got[i]
        small = next((r for r, row in enumerate(rows) if len(row) < 3), None)
        if small is not None:
            self.fail(lines[small], f"face {small} has {len(rows[small])} vertices "
                                    f"(expected at least 3)")

        def resolve(n: int) -> tuple[np.ndarray, np.ndarray]:
            self._in_range(rows, lines, n, "face")
            return _flat(rows), np.array([len(r) for r in rows], np.int64)
        return resolve

    def edges(self, el: Element) -> EdgeResolver:
        """A function of the vertex count: the checked (m, 2) vertex pairs."""
        ix = [_index(el, "vertex1"), _index(el, "vertex2")]
        got, lines = self._rows(el, ix, self._int)
        pairs = list(zip(got[ix[0]], got[ix[1]], strict=True))

        def resolve(n: int) -> np.ndarray:
            self._in_range(pairs, lines, n, "edge")
            return np.array(pairs, np.int64).reshape(-1, 2)
        return resolve

    def _in_range(self, rows: list, lines: list[int], n: int, what: str) -> None:
        """Checked on Python ints first, so that a huge index is reported as written."""
        for r, row in enumerate(rows):
            if isinstance(row, np.ndarray):         # a long row's items
                bad = np.flatnonzero((row < 0) | (row >= n))
                row = row[bad[:1]].tolist()
            for v in row:
                if not 0 <= v < n:
                    self.fail(lines[r], f"{what} {r} names vertex {v}, but the vertex element "
                                        f"has {c.vertex_span(n)}")

    def skip(self, el: Element) -> None:
        self._rows(el, [], self._int)       # nothing wanted: never converts

    def finish(self) -> None:
        """Notes, once each, for the extra values and the rows past the counts."""
        if self.extra:
            n = len(self.extra)
            rows = "this row holds" if n == 1 else f"{n} rows, from this one on, hold"
            self.reading.note(self.first + self.extra[0],
                              f"{rows} more values than the header declares for the element: "
                              f"the extra values are ignored")
        past = [k for k in range(self.k, len(self.lines))
                if self.lines[k] and not self.lines[k].isspace()]
        if past:
            n = len(past)
            lines = "a line" if n == 1 else f"{n} lines, from this one on,"
            self.reading.note(self.first + past[0],
                              f"{lines} after the last row the header counts "
                              f"{'is' if n == 1 else 'are'} ignored")
