"""PLY (Stanford polygon files), ASCII and binary of either byte order.

A small reader of our own: plyfile is GPL-licensed and meshio calls sys.exit on
bad input, and we need errors that name the line.  Read: element `vertex`
(x, y, z), `face` (list `vertex_indices` or `vertex_index`) and `edge` (`vertex1`,
`vertex2`).  Every other property (normals, colours, uv, custom) and element is
stepped over without being interpreted, so an odd value there is harmless.
"""

from __future__ import annotations

import re
import struct

import numpy as np

from . import common as c
from .errors import ModelFormatError

_TYPES = {"char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1",
          "short": "i2", "int16": "i2", "ushort": "u2", "uint16": "u2",
          "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
          "float": "f4", "float32": "f4", "double": "f8", "float64": "f8"}
_FORMATS = {b"ascii": None, b"binary_little_endian": "<", b"binary_big_endian": ">"}
_END = re.compile(rb"(?m)^end_header[ \t]*\r?(?:\n|\Z)")
_FACE_LISTS = ("vertex_indices", "vertex_index")


class _Prop:
    def __init__(self, name, code, count_code=None):
        self.name, self.code, self.count_code = name, code, count_code   # count_code: lists only


class _Element:
    def __init__(self, name, count, line):
        self.name, self.count, self.line, self.props = name, count, line, []

    def prop(self, *names):
        for i, p in enumerate(self.props):
            if p.name in names:
                return i, p
        return None, None


def parse(data: bytes, path) -> tuple:
    """(vertices (n, 3) float64, edges (m, 2) int64, faces list of (k,) int64, "")."""
    if data.startswith(c.BOM):
        data = data[len(c.BOM):]
    endian, elements, body, header_lines = _header(data, path)
    reader = _AsciiBody(data, body, header_lines, path) if endian is None else \
        _BinaryBody(data, body, endian, path)
    vertices, pairs, flat, sizes = None, [], [], []
    for el in elements:
        if el.name == "vertex":
            vertices = reader.vertices(el)
        elif el.name == "face":
            f, s = reader.faces(el, len(vertices) if vertices is not None else 0)
            flat.append(f)
            sizes.append(s)
            pairs.append(c.boundary_pairs(f, s))
        elif el.name == "edge":
            pairs.append(reader.edges(el, len(vertices) if vertices is not None else 0))
        else:
            reader.skip(el)
    reader.finish()
    flat = np.concatenate(flat) if flat else np.zeros(0, np.int64)
    sizes = np.concatenate(sizes) if sizes else np.zeros(0, np.int64)
    allp = np.concatenate(pairs) if pairs else np.zeros((0, 2), np.int64)
    return vertices, c.union_edges(allp, len(vertices)), c.split_faces(flat, sizes), ""


# -- header -----------------------------------------------------------------------
def _header(data: bytes, path):
    """(endian: None for ASCII or '<' / '>', elements, body offset, header line count)."""
    if not (data.startswith(b"ply\n") or data.startswith(b"ply\r\n")):
        raise ModelFormatError(path, 1, "the file does not start with 'ply' (expected a PLY header)")
    end = _END.search(data)
    if end is None:
        raise ModelFormatError(path, None, "the header has no 'end_header' line")
    head = data[:end.start()].split(b"\n")
    endian, fmt_seen, elements = None, False, []
    for k, raw in enumerate(head[1:], start=2):
        toks = raw.split()
        if not toks or toks[0] in (b"comment", b"obj_info"):
            continue
        def fail(what, k=k):
            raise ModelFormatError(path, k, what)
        word = toks[0]
        if word == b"format":
            if len(toks) != 3 or toks[1] not in _FORMATS:
                fail("bad format line (expected 'format ascii 1.0', 'format binary_little_endian "
                     "1.0' or 'format binary_big_endian 1.0')")
            endian, fmt_seen = _FORMATS[toks[1]], True
        elif word == b"element":
            n = c.parse_int(toks[2]) if len(toks) == 3 else None
            if n is None or n < 0:
                fail("bad element line (expected 'element <name> <count>')")
            name = toks[1].decode("utf-8", "replace")
            if any(e.name == name for e in elements):
                fail(f"a second element '{name}' (expected each element once)")
            elements.append(_Element(name, n, k))
        elif word == b"property":
            if not elements:
                fail("a property before any element (expected 'element <name> <count>' first)")
            if len(toks) == 5 and toks[1] == b"list":
                cnt, item = _TYPES.get(toks[2].decode("ascii", "replace")), \
                    _TYPES.get(toks[3].decode("ascii", "replace"))
                if cnt is None or item is None or cnt[0] == "f":
                    fail(f"bad list property (expected 'property list <integer type> <type> <name>' "
                         f"with types from {', '.join(_TYPES)})")
                elements[-1].props.append(_Prop(toks[4].decode("utf-8", "replace"), item, cnt))
            elif len(toks) == 3 and toks[1].decode("ascii", "replace") in _TYPES:
                elements[-1].props.append(_Prop(toks[2].decode("utf-8", "replace"),
                                                _TYPES[toks[1].decode("ascii")]))
            else:
                fail(f"bad property line (expected 'property <type> <name>' with a type from "
                     f"{', '.join(_TYPES)}, or 'property list ...')")
        else:
            fail(f"unknown header line {c.show(raw.strip())} (expected format, element, "
                 f"property, comment or end_header)")
    end_line = len(head)             # head ends with the (empty) start of that line
    if not fmt_seen:
        raise ModelFormatError(path, end_line, "the header has no 'format' line")
    vertex = next((e for e in elements if e.name == "vertex"), None)
    if vertex is None or vertex.count == 0:
        raise ModelFormatError(path, vertex.line if vertex else end_line,
                               "no vertices (expected 'element vertex <count>' with a count above 0)")
    if elements.index(vertex) > min((elements.index(e) for e in elements
                                     if e.name in ("face", "edge")), default=len(elements)):
        raise ModelFormatError(path, vertex.line, "the vertex element comes after the faces or "
                                                  "edges that name its vertices (expected it first)")
    for axis in "xyz":
        i, p = vertex.prop(axis)
        if p is None or p.count_code:
            raise ModelFormatError(path, vertex.line, f"the vertex element has no scalar '{axis}' "
                                                      f"property (expected x, y and z)")
    for e in elements:
        if e.name == "face":
            i, p = e.prop(*_FACE_LISTS)
            if p is None or not p.count_code:
                raise ModelFormatError(path, e.line, "the face element has no list property "
                                                     "'vertex_indices' (or 'vertex_index')")
        elif e.name == "edge":
            for n in ("vertex1", "vertex2"):
                i, p = e.prop(n)
                if p is None or p.count_code:
                    raise ModelFormatError(path, e.line, f"the edge element has no scalar "
                                                         f"property '{n}'")
    body = end.end()
    _check_counts(data, body, endian, elements, path)
    return endian, elements, body, data.count(b"\n", 0, body)


def _check_counts(data, body, endian, elements, path):
    """Refuse, before reading anything, counts that the rest of the file cannot hold:
    a binary row needs at least its scalars and list lengths, an ASCII row a line."""
    if endian is None:
        room, unit = data.count(b"\n", body) + 1, "lines"
    else:
        room, unit = len(data) - body, "bytes"
    need = 0
    for e in elements:
        if not e.props:
            raise ModelFormatError(path, e.line, f"element {e.name} has no properties "
                                                 f"(expected 'property ...' lines after it)")
        per_row = 1 if endian is None else sum(
            np.dtype(p.count_code or p.code).itemsize for p in e.props)
        need += e.count * per_row
        if need > room:
            raise ModelFormatError(path, e.line, f"element {e.name} {e.count} claims more rows than "
                                                 f"the file can hold ({room} {unit} after the header)")


def _check_xyz(xyz: np.ndarray, fail_row):
    bad = ~(np.isfinite(xyz).all(axis=1) & (np.abs(xyz) <= c.MAX_COORDINATE).all(axis=1))
    if bad.any():
        r = int(np.flatnonzero(bad)[0])
        fail_row(r, f"vertex {r} has the coordinates {tuple(xyz[r].tolist())} (expected finite "
                    f"numbers of magnitude at most {c.MAX_TEXT})")


def _check_refs(flat, sizes, n, el, fail_row):
    """flat (t,) indices of rows of `sizes` (f,); fail_row(row, message) raises."""
    bad = (flat < 0) | (flat >= n)
    if bad.any():
        r = int(np.searchsorted(np.cumsum(sizes), np.flatnonzero(bad)[0], side="right"))
        v = int(flat[np.flatnonzero(bad)[0]])
        fail_row(r, f"{el} {r} names vertex {v}, but the vertex element has "
                    f"{c.vertex_span(n)}")


# -- binary -----------------------------------------------------------------------
class _BinaryBody:
    def __init__(self, data, offset, endian, path):
        self.data, self.off, self.e, self.path = data, offset, endian, path

    def fail(self, what):
        raise ModelFormatError(self.path, None, what)

    def _rows(self, el, wanted):
        """{property index: values} for the wanted properties of every row of el:
        scalars as (count,) arrays, lists as (flat (t,), sizes (count,))."""
        if all(p.count_code is None for p in el.props):
            dt = np.dtype([(f"p{i}", self.e + p.code) for i, p in enumerate(el.props)])
            arr = self._frombuffer(el, dt)
            return {i: arr[f"p{i}"] for i in wanted}
        got = self._uniform(el, wanted)
        return got if got is not None else self._row_by_row(el, wanted)

    def _frombuffer(self, el, dt):
        need = el.count * dt.itemsize
        if self.off + need > len(self.data):
            self.fail(f"the file ends inside element '{el.name}' (expected "
                      f"{c.count(el.count, 'rows')} of {dt.itemsize} bytes, {need} in all, "
                      f"but only {len(self.data) - self.off} remain)")
        arr = np.frombuffer(self.data, dt, el.count, self.off)
        self.off += need
        return arr

    def _uniform(self, el, wanted):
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
                if n < 0:
                    return None
                fields += [(f"n{i}", self.e + p.count_code), (f"p{i}", self.e + p.code, (n,))]
                off += size + n * np.dtype(p.code).itemsize
            else:
                fields.append((f"p{i}", self.e + p.code))
                off += np.dtype(p.code).itemsize
        dt = np.dtype(fields)
        if self.off + el.count * dt.itemsize > len(self.data):
            return None
        arr = np.frombuffer(self.data, dt, el.count, self.off)
        for i, p in enumerate(el.props):
            if p.count_code and (arr[f"n{i}"] != dt[f"p{i}"].shape[0]).any():
                return None
        self.off += el.count * dt.itemsize
        out = {}
        for i in wanted:
            if el.props[i].count_code:
                v = arr[f"p{i}"]
                out[i] = (v.reshape(-1), np.full(el.count, v.shape[1] if v.ndim == 2 else 0, np.int64))
            else:
                out[i] = arr[f"p{i}"]
        return out

    def _row_by_row(self, el, wanted):
        data, off = self.data, self.off
        vals = {i: [] for i in wanted}
        sizes = {i: [] for i in wanted}
        for r in range(el.count):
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
        out = {}
        for i in wanted:
            flat = np.concatenate(vals[i]) if vals[i] else np.zeros(0)
            out[i] = (flat, np.array(sizes[i], np.int64)) if el.props[i].count_code else flat
        return out

    def _short(self, el, r):
        self.fail(f"the file ends inside {el.name} {r} (expected {el.count} {el.name} rows)")

    def _fail_row(self, el):
        return lambda r, what: self.fail(f"{what} (in the binary {el.name} data)")

    def vertices(self, el):
        ix = [el.prop(a)[0] for a in "xyz"]
        got = self._rows(el, ix)
        xyz = np.stack([np.asarray(got[i], np.float64) for i in ix], axis=1)
        _check_xyz(xyz, self._fail_row(el))
        return xyz

    def faces(self, el, n):
        i, _ = el.prop(*_FACE_LISTS)
        flat, sizes = self._rows(el, [i])[i]
        return _faces_out(flat, sizes, n, el, self._fail_row(el))

    def edges(self, el, n):
        ix = [el.prop("vertex1")[0], el.prop("vertex2")[0]]
        got = self._rows(el, ix)
        e = np.stack([np.asarray(got[i]) for i in ix], axis=1)
        return _edges_out(e, n, el, self._fail_row(el))

    def skip(self, el):
        self._rows(el, [])

    def finish(self):
        pass        # bytes after the last element are padding some writers add


def _sc(code: str) -> str:
    """struct format character for a numpy type code such as 'u1'."""
    return {"i1": "b", "u1": "B", "i2": "h", "u2": "H", "i4": "i", "u4": "I"}[code]


def _faces_out(flat, sizes, n, el, fail_row):
    sizes = np.asarray(sizes, np.int64)
    small = sizes < 3
    if small.any():
        r = int(np.flatnonzero(small)[0])
        fail_row(r, f"face {r} has {int(sizes[r])} vertices (expected at least 3)")
    flat = _as_int(flat, el, fail_row)
    _check_refs(flat, sizes, n, "face", fail_row)
    return flat, sizes


def _edges_out(e, n, el, fail_row):
    e = _as_int(e, el, fail_row).reshape(-1, 2)
    _check_refs(e.reshape(-1), np.full(len(e), 2), n, "edge", fail_row)
    return e


def _as_int(a, el, fail_row):
    a = np.asarray(a)
    if a.dtype.kind == "f":
        bad = ~np.isfinite(a) | (a != np.round(a)) if a.size else np.zeros(0, bool)
        if bad.any():
            fail_row(0, f"the {el.name} element holds a vertex index that is not a whole number")
        a = np.clip(a, -1, 2 ** 62)
    return a.astype(np.int64)


# -- ASCII ------------------------------------------------------------------------
class _AsciiBody:
    """One element row per line, as every PLY writer puts them."""

    def __init__(self, data, offset, header_lines, path):
        self.lines = data[offset:].split(b"\n")
        self.k = 0                      # next line to read
        self.first = header_lines + 1   # line number of self.lines[0]
        self.path = path

    def fail(self, k, what):
        raise ModelFormatError(self.path, self.first + k, what)

    def _next(self, el, r):
        while self.k < len(self.lines):
            toks = self.lines[self.k].split()
            self.k += 1
            if toks:
                return self.k - 1, toks
        last = len(self.lines) - (1 if len(self.lines) > 1 and not self.lines[-1] else 0)
        self.fail(last - 1, f"the file ends after {r} of the {el.count} {el.name} rows "
                            f"(expected one line for each)")

    def _rows(self, el, wanted, convert):
        """Per wanted property index: list of (line, tokens) of every row."""
        out = {i: [] for i in wanted}
        lines = []
        for r in range(el.count):
            k, toks = self._next(el, r)
            lines.append(k)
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
                self.fail(k, f"{el.name} {r} has {len(toks)} values, more than its properties "
                             f"declare ({t})")
        return out, lines

    def _float(self, tok, k, r, el, axis="x"):
        x, err = c.float_field(tok, f"vertex {r}: {axis}")
        if err:
            self.fail(k, err)
        return x

    def _int(self, tok, k, r, el, _name=None):
        v = c.parse_int(tok)
        if v is None:
            self.fail(k, f"{el.name} {r} names vertex {c.show(tok)}, which is not a whole number")
        return v

    def _fail_row(self, lines):
        return lambda r, what: self.fail(lines[r], what)

    def vertices(self, el):
        ix = [el.prop(a)[0] for a in "xyz"]
        start = self.k
        fast = c.fast_float_rows(b"\n".join(self.lines[start:start + el.count]))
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

    def faces(self, el, n):
        i, _ = el.prop(*_FACE_LISTS)
        got, lines = self._rows(el, [i], self._int)
        rows = got[i]
        self._in_range(rows, lines, n, "face")
        flat = np.array([v for r in rows for v in r], np.int64)
        sizes = np.array([len(r) for r in rows], np.int64)
        return _faces_out(flat, sizes, n, el, self._fail_row(lines))

    def edges(self, el, n):
        ix = [el.prop("vertex1")[0], el.prop("vertex2")[0]]
        got, lines = self._rows(el, ix, self._int)
        pairs = list(zip(got[ix[0]], got[ix[1]], strict=True))
        self._in_range(pairs, lines, n, "edge")
        return _edges_out(np.array(pairs, np.int64).reshape(-1, 2), n, el, self._fail_row(lines))

    def _in_range(self, rows, lines, n, what):
        """Checked on Python ints first, so that a huge index is reported as written."""
        for r, row in enumerate(rows):
            for v in row:
                if not 0 <= v < n:
                    self.fail(lines[r], f"{what} {r} names vertex {v}, but the vertex element "
                                        f"has {c.vertex_span(n)}")

    def skip(self, el):
        self._rows(el, [], None)

    def finish(self):
        for k in range(self.k, len(self.lines)):
            if self.lines[k].split():
                self.fail(k, "a line after the last element row (expected the element "
                             "counts in the header to match the file)")
