"""Geomview OFF and its variants, as MeshLab and friends write them.

    OFF                      or COFF, NOFF, STOFF, CNOFF, ... (extra per-vertex
    8 6 12                   values: normals, colours, texture coordinates)
    x y z [extra ...]        nv vertex rows, one per line
    k i1 ... ik [colour]     nf face rows, k >= 3, indices from 0

The counts may share the header's line ("OFF 8 6 12"); the edge count is ignored;
'#' starts a comment.  4OFF, nOFF and binary OFF are refused with a message.
"""

from __future__ import annotations

import re
from collections.abc import Iterator

import numpy as np

from . import common as c
from .errors import ModelFormatError

_HEADER = re.compile(rb"(ST)?(C)?(N)?(4)?(n)?OFF")


def parse(data: bytes, path: str, reading: c.Reading | None = None) -> tuple:
    """(vertices (n, 3) float64, edges (m, 2) int64, faces FaceRuns, "")."""
    reading = reading or c.Reading(path, len(data))
    lines = c.strip_comments(c.as_text(data)).split(b"\n")
    nv, nf, body, counts_line = _header(lines, path)
    reading.step()
    got = _fast(lines, body, nv, nf)
    if got is None:
        got = _slow(lines, body, nv, nf, counts_line, path, reading)
    vertices, flat, sizes = got
    pairs = c.boundary_pairs(flat, sizes)
    return vertices, c.union_edges(pairs, nv), c.split_faces(flat, sizes), ""


def _nonblank(lines: list[bytes], start: int) -> Iterator[tuple[int, bytes]]:
    """(index, line) of each non-blank line from lines[start] on."""
    for k in range(start, len(lines)):
        if lines[k] and not lines[k].isspace():
            yield k, lines[k]


def _eof(lines: list[bytes]) -> int:
    """Number of the last line (a final newline does not start one)."""
    return len(lines) - 1 if len(lines) > 1 and not lines[-1] else len(lines)


def _header(lines: list[bytes], path: str) -> tuple[int, int, int, int]:
    """(nv, nf, index of the first vertex line, line number of the counts)."""
    rows = _nonblank(lines, 0)
    first = next(rows, None)
    if first is None:
        raise ModelFormatError(path, 1, "the file is empty (expected 'OFF' and then the counts)")
    k, line = first
    toks = line.split(None, 4)          # no more than the header and counts need
    m = _HEADER.fullmatch(toks[0])
    if not m:
        raise ModelFormatError(path, k + 1, f"{c.show(toks[0])} is not an OFF header "
                                            f"(expected OFF, COFF, NOFF, STOFF, ...)")
    if m.group(4) or m.group(5):
        raise ModelFormatError(path, k + 1, f"{c.show(toks[0])}: 4-D and n-D OFF files are not "
                                            f"supported (expected 3-D vertices: OFF, COFF, NOFF, ...)")
    rest = toks[1:]
    if rest and rest[0].upper() == b"BINARY":
        raise ModelFormatError(path, k + 1, "binary OFF is not supported (expected a text OFF file)")
    if not rest:
        nxt = next(rows, None)
        if nxt is None:
            raise ModelFormatError(path, k + 1, "the file ends after the header "
                                                "(expected the counts: vertices faces edges)")
        k, rest = nxt[0], nxt[1].split(None, 3)
    counts_at = k + 1
    nums = [c.parse_int(t) for t in rest[:3]]
    counts = [n for n in nums if n is not None and n >= 0]
    if len(rest) not in (2, 3) or len(counts) < len(nums):
        shown = " ".join(t.decode("utf-8", "backslashreplace") for t in rest)
        if len(shown) > 60:
            shown = shown[:57] + "..."
        raise ModelFormatError(path, counts_at, f"the counts '{shown}' are not 'vertices faces edges' "
                                                f"(expected two or three whole numbers like 8 6 12)")
    nv, nf = counts[0], counts[1]
    if nv == 0:
        raise ModelFormatError(path, counts_at, "the counts say 0 vertices: no vertices "
                               "(expected at least one)")
    # Every vertex and face needs a line; a larger claim is wrong, and refusing it
    # here means nothing is ever sized by it.
    left = _eof(lines) - (k + 1)
    if nv + nf > left:
        raise ModelFormatError(path, counts_at, f"the counts claim {c.count(nv, 'vertices')} and "
                                                f"{c.count(nf, 'faces')}, but only "
                                                f"{c.count(left, 'lines')} follow (expected one line "
                                                f"for each)")
    return nv, nf, k + 1, counts_at


def _fast(lines: list[bytes], body: int, nv: int, nf: int
          ) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """The same as _slow for files with no blank lines inside the tables, or None."""
    if max(map(len, lines[body:]), default=0) > c.LONG_LINE:
        return None                 # before any copy: _slow reads it piece by piece
    vparsed = c.fast_float_rows(b"\n".join(lines[body:body + nv]))
    fparsed = c.fast_int_rows(b"\n".join(lines[body + nv:body + nv + nf])) if nf else \
        (np.zeros(0, np.int64), np.zeros(0, np.int64))
    tail = b"".join(lines[body + nv + nf:])
    if vparsed is None or fparsed is None or (tail and not tail.isspace()):
        return None
    vals, counts = vparsed
    if len(counts) != nv or (counts < 3).any():
        return None
    vertices = vals[c.row_starts(counts)[:, None] + np.arange(3)]
    if not (np.isfinite(vertices).all() and (np.abs(vertices) <= c.MAX_COORDINATE).all()):
        return None
    if nf == 0:
        return vertices, np.zeros(0, np.int64), np.zeros(0, np.int64)
    ivals, fcounts = fparsed
    if len(fcounts) != nf or (fcounts < 1).any():
        return None
    starts = c.row_starts(fcounts)
    sizes = ivals[starts]
    if (sizes < 3).any() or (fcounts < sizes + 1).any():
        return None
    # Position of each value within its row: 1..size are indices, the rest colour.
    pos = np.arange(len(ivals)) - np.repeat(starts, fcounts)
    flat = ivals[(pos >= 1) & (pos <= np.repeat(sizes, fcounts))]
    if ((flat < 0) | (flat >= nv)).any():
        return None
    return vertices, flat, sizes


def _slow(lines: list[bytes], body: int, nv: int, nf: int, counts_line: int, path: str,
          reading: c.Reading) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(vertices (n, 3), face indices (t,), face sizes (f,)), row by row."""
    vertices: list[list[float]] = []
    flat: list[int] = []
    sizes: list[int] = []
    done_flat: list[np.ndarray] = []            # arrays, before flat
    rows = _nonblank(lines, body)
    for i in range(nv):
        reading.row(i)
        row = next(rows, None)
        if row is None:
            raise ModelFormatError(path, _eof(lines), f"the file ends after {i} of the {nv} vertices "
                                                     f"announced on line {counts_line}")
        k, line = row
        toks = line.split(None, 3)              # x, y and z; the rest is not read
        if len(toks) < 3:
            raise ModelFormatError(path, k + 1, f"vertex {i} has {len(toks)} values (expected x y z, "
                                                f"optionally followed by normals, colours, ...)")
        xyz = []
        for axis, tok in zip("xyz", toks[:3], strict=True):
            x, err = c.float_field(tok, f"vertex {i}: {axis}")
            if err:
                raise ModelFormatError(path, k + 1, err)
            assert x is not None                # float_field: a value or an error
            xyz.append(x)
        vertices.append(xyz)
    for j in range(nf):
        reading.row(j)
        row = next(rows, None)
        if row is None:
            raise ModelFormatError(path, _eof(lines), f"the file ends after {j} of the {nf} faces "
                                                     f"announced on line {counts_line}")
        k, line = row
        if len(line) > c.LONG_LINE:
            done_flat += [np.array(flat, dtype=np.int64), _long_face(line, j, nv, k, path, reading)]
            flat = []
            sizes.append(len(done_flat[-1]))
            continue
        toks = line.split()
        size = c.parse_int(toks[0])
        if size is None or size < 3:
            raise ModelFormatError(path, k + 1, f"face {j} starts with {c.show(toks[0])} (expected "
                                                f"its number of vertices, 3 or more)")
        if len(toks) - 1 < size:
            raise ModelFormatError(path, k + 1, f"face {j} says {size} vertices but lists "
                                                f"{len(toks) - 1} (expected {size} indices)")
        for tok in toks[1:size + 1]:
            v = c.parse_int(tok)
            if v is None or not 0 <= v < nv:
                what = c.show(tok) if v is None else str(v)
                raise ModelFormatError(path, k + 1, f"face {j} names vertex {what}, but there are "
                                                    f"{c.vertex_span(nv)}")
            flat.append(v)
        sizes.append(size)
    extra = next(rows, None)
    if extra is not None:
        raise ModelFormatError(path, extra[0] + 1, f"a line after the last of the {nf} faces "
                                                   f"announced on line {counts_line} (expected the "
                                                   f"counts to match the file)")
    done_flat.append(np.array(flat, dtype=np.int64))
    return (np.array(vertices, dtype=np.float64).reshape(-1, 3),
            np.concatenate(done_flat).astype(np.int64), np.array(sizes, dtype=np.int64))


def _long_face(line: bytes, j: int, nv: int, k: int, path: str, reading: c.Reading) -> np.ndarray:
    """Face j's (size,) indices from a line longer than LONG_LINE, checked in the
    order and with the messages of _slow; what follows them is not read."""
    row = c.LongRow(line, reading)
    first = row.next()
    assert first is not None        # _nonblank gave the line: it has a first token
    size = c.parse_int(first)
    if size is None or size < 3:
        raise ModelFormatError(path, k + 1, f"face {j} starts with {c.show(first)} (expected "
                                            f"its number of vertices, 3 or more)")
    listed = row.count(size)
    if listed < size:
        raise ModelFormatError(path, k + 1, f"face {j} says {size} vertices but lists "
                                            f"{listed} (expected {size} indices)")

    def check(tok: bytes) -> int:
        v = c.parse_int(tok)
        if v is None or not 0 <= v < nv:
            what = c.show(tok) if v is None else str(v)
            raise ModelFormatError(path, k + 1, f"face {j} names vertex {what}, but there are "
                                                f"{c.vertex_span(nv)}")
        return v
    return row.ints(size, check, lambda v: (v, (v >= 0) & (v < nv)), dtype=c.index_dtype(nv))
