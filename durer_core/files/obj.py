"""Wavefront OBJ, as Blender, MeshLab, CAD exporters and hand editors write it.

Read: `v x y z` (trailing w or r g b ignored), `f` with i, i/t, i//n, i/t/n and
negative (relative) indices, `l` polylines, a trailing backslash continuing a line,
the first `o` as the name.  Ignored: vt, vn, vp, g, s, usemtl, mtllib (never opened)
and any unknown statement.
"""

from __future__ import annotations

import re
from collections.abc import Iterator

import numpy as np

from . import common as c
from .errors import ModelFormatError

# v, f and l statements: the keyword alone, then whitespace or the end of the line.
# Searched in b"\n" + text (see common.py for why the leading newline).
_WS = rb"[ \t\r\x0b\x0c]*"
_STMT = {k: re.compile(rb"\n" + _WS + k + rb"(?![^ \t\r\x0b\x0c\n])([^\n]*)") for k in (b"v", b"f", b"l")}
_ANY = re.compile(rb"\n" + _WS + rb"([vfl])(?![^ \t\r\x0b\x0c\n])([^\n]*)")
_FL = re.compile(rb"\n" + _WS + rb"[fl](?![^ \t\r\x0b\x0c\n])")
_NAME = re.compile(rb"\n" + _WS + rb"o[ \t\x0b\x0c]+([^\n]*)")
# "/t/n" after a vertex index; only the index is used.
_SEPARATORS = [bytes([b]) for b in c.WHITESPACE]
_SLASHES = re.compile(rb"/[^ \t\r\x0b\x0c\n]*")


def parse(data: bytes, path: str, reading: c.Reading | None = None) -> tuple:
    """(vertices (n, 3) float64, edges (m, 2) int64, faces FaceRuns, name).

    edges: the `l` segments, two-vertex `f` statements and the sides of the faces,
    each unordered pair once, in order of first appearance and oriented as first seen."""
    reading = reading or c.Reading(path, len(data))
    text = c.strip_comments(c.as_text(data))
    m = _NAME.search(b"\n" + text)
    name = m.group(1).strip(c.WHITESPACE).decode("utf-8", "replace") if m else ""
    joined, runs = join_continuations(text)
    got = _fast(joined, reading)
    if got is None:
        got = _slow(joined, runs, path, reading)
    vertices, pairs, face_flat, face_counts = got
    if len(vertices) == 0:
        raise ModelFormatError(path, c.last_line(text), "no vertices (expected 'v x y z' lines)")
    edges = c.union_edges(pairs, len(vertices))
    return vertices, edges, c.split_faces(face_flat, face_counts), name


# -- the fast path: all v, f and l statements at once -------------------------------
def _fast(text: bytes, reading: c.Reading
          ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None:
    """(vertices, pairs (m, 2) in statement order, face indices, face sizes) as _slow
    gives them, or None when anything is irregular (then _slow decides)."""
    if c.has_long_line(text):
        return None                 # before any copy: _slow reads it piece by piece
    t = b"\n" + text
    found = {k: _STMT[k].findall(t) for k in (b"v", b"f", b"l")}
    kinds = _statement_kinds(t, found)
    bodies = {k: b"\n".join(r) for k, r in found.items()}
    is_v = kinds == ord("v")
    if not is_v.any():
        return None
    vertices = _fast_vertices(bodies[b"v"])
    if vertices is None:
        return None
    done = len(bodies[b"v"])                    # about the bytes read so far
    reading.step(done)
    seen_before = np.cumsum(is_v)               # v statements up to each statement
    order = np.arange(len(kinds))
    pairs: list[np.ndarray] = []
    keys: list[np.ndarray] = []
    face_flat, face_counts = np.zeros(0, np.int64), np.zeros(0, np.int64)
    for kw, least in ((b"f", 3), (b"l", 2)):
        sel = kinds == ord(kw)
        if not sel.any():
            continue
        got = _fast_refs(bodies[kw], least, seen_before[sel])
        if got is None:
            return None
        done += len(bodies[kw])
        reading.step(done)
        resolved, rc = got
        seq = np.repeat(order[sel], rc)
        if kw == b"f":
            face_flat, face_counts = resolved, rc
            pairs.append(c.boundary_pairs(resolved, rc))
            keys.append(seq)
        else:
            p, k = _polyline_pairs(resolved, rc, seq)
            pairs.append(p)
            keys.append(k)
    return vertices, _in_statement_order(pairs, keys), face_flat, face_counts


def _statement_kinds(t: bytes, bodies: dict) -> np.ndarray:
    """(s,) uint8: b"v", b"f" or b"l" for each statement, in file order."""
    first = _FL.search(t)
    if first is None or not (bodies[b"f"] and bodies[b"l"]) \
            and not _STMT[b"v"].search(t, first.start()):
        # The usual file: every v before the first f or l, and faces or polylines
        # but not both, so statement order needs no bookkeeping.
        return np.frombuffer(b"v" * len(bodies[b"v"]) + b"f" * len(bodies[b"f"])
                             + b"l" * len(bodies[b"l"]), dtype=np.uint8)
    return np.frombuffer(b"".join(k for k, _ in _ANY.findall(t)), dtype=np.uint8)


def _fast_vertices(v_text: bytes) -> np.ndarray | None:
    """(n, 3) float64 from the bodies of the v statements, or None."""
    parsed = c.fast_float_rows(v_text)
    if parsed is None:
        return None
    vals, counts = parsed
    if (counts < 3).any():
        return None
    vertices = vals[c.row_starts(counts)[:, None] + np.arange(3)]
    if not (np.isfinite(vertices).all() and (np.abs(vertices) <= c.MAX_COORDINATE).all()):
        return None
    return vertices


def _fast_refs(refs_text: bytes, least: int, have: np.ndarray
               ) -> tuple[np.ndarray, np.ndarray] | None:
    """(indices from 0 (t,), size of each statement (s,)) for the bodies of the f or l
    statements, each of which has `have` vertices above it; or None."""
    indices = _indices_only(refs_text)
    parsed = None if indices is None else c.fast_int_rows(indices)
    if parsed is None:
        return None
    refs, rc = parsed
    if (rc < least).any() or (refs == 0).any():
        return None
    have = np.repeat(have, rc)
    resolved = np.where(refs > 0, refs - 1, have + refs)
    if ((resolved < 0) | (resolved >= have)).any():
        return None
    return resolved, rc


def _indices_only(refs_text: bytes) -> bytes | None:
    """The text with each "/t/n" after a vertex index removed, or None when a token
    has no index ("/2"), which would vanish: the slow path names it."""
    if b"/" in refs_text:
        if refs_text.startswith(b"/") or any(w + b"/" in refs_text for w in _SEPARATORS):
            return None
        refs_text = _SLASHES.sub(b"", refs_text)
    return refs_text


def _polyline_pairs(resolved: np.ndarray, rc: np.ndarray, seq: np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray]:
    """The segments of `l` polylines and the statement number of each."""
    last = c.row_starts(rc) + rc - 1     # no segment from a polyline's end onward
    ok = np.ones(len(resolved), dtype=bool)
    ok[last] = False
    return np.stack([resolved[:-1], resolved[1:]], axis=1)[ok[:-1]], seq[ok]


def _in_statement_order(pairs: list[np.ndarray], keys: list[np.ndarray]) -> np.ndarray:
    if not pairs:
        return np.zeros((0, 2), np.int64)
    allp, allk = np.concatenate(pairs), np.concatenate(keys)
    return allp[np.argsort(allk, kind="stable")]


# -- backslash continuations --------------------------------------------------------
_HSPACE = np.zeros(256, dtype=bool)
_HSPACE[list(b" \t\r\x0b\x0c")] = True
_SOLID = re.compile(rb"[^ \t\r\x0b\x0c]")
_STEP = 1 << 18


def join_continuations(text: bytes) -> tuple[bytes, tuple[list, list]]:
    """(the text with each backslash continuation joined, runs).

    A line whose last byte but spaces is a backslash goes on in the next: the
    backslash, the spaces and the newline become one space.  runs = (lines, counts):
    joined line lines[i] (from 0) holds counts[i] newlines that were removed, so that
    messages can name physical lines.  numpy, 256 KB at a time: 20 million
    continuations take neither a Python step nor an object each."""
    if b"\\" not in text:
        return text, ([], [])
    a, n = np.frombuffer(text, np.uint8), len(text)
    out, lines, counts = [], [], []
    drop_until = newlines = removed = 0
    for s in range(0, n, _STEP):
        e = min(s + _STEP, n)
        sub = a[s:e]
        bs = np.flatnonzero(sub == 92) + s
        solid = np.flatnonzero(~_HSPACE[sub]) + s
        k = np.searchsorted(solid, bs + 1)
        after = solid[np.minimum(k, len(solid) - 1)]        # next byte but spaces
        if len(bs) and k[-1] == len(solid):    # only the last backslash can see past e
            m = _SOLID.search(text, e)
            after[-1] = m.start() if m else n
        at_nl = after < n
        at_nl[at_nl] = a[after[at_nl]] == 10
        cont = at_nl | (after == n)
        b, end, at_nl = bs[cont], np.where(at_nl[cont], after[cont] + 1, n), at_nl[cont]
        # drop (b, end) of each, and what an earlier chunk's continuation left
        delta = np.zeros(e - s + 1, np.int8)
        if drop_until > s:
            delta[0] += 1
            delta[min(drop_until, e) - s] -= 1
        delta[b + 1 - s] += 1
        delta[np.minimum(end, e) - s] -= 1
        keep = np.cumsum(delta[:-1], dtype=np.int8) == 0
        piece = sub.copy()
        piece[b - s] = 32
        out.append(piece[keep].tobytes())
        if len(end):
            drop_until = max(drop_until, int(end[-1]))
        # the joined line of each removed newline: newlines before it, less those removed
        nl = np.flatnonzero(sub == 10) + s
        rank = newlines + np.searchsorted(nl, b[at_nl])
        at = rank - (removed + np.arange(len(rank)))
        if len(at):
            u, cnt = np.unique(at, return_counts=True)
            lines += u.tolist()
            counts += cnt.tolist()
        newlines += len(nl)
        removed += len(rank)
    return b"".join(out), (lines, counts)


# -- the slow path: line by line; it defines what is accepted ----------------------
def _logical_lines(text: bytes, runs: tuple[list, list]) -> Iterator[tuple[int, bytes]]:
    """(first physical line, content) of each line of the joined text."""
    lines, counts = runs
    i = before = 0
    for j, line in enumerate(text.split(b"\n")):
        while i < len(lines) and lines[i] < j:
            before += counts[i]
            i += 1
        yield j + 1 + before, line


def _ref(tok: bytes, have: int, lineno: int, path: str, kw: str) -> int:
    head = tok.split(b"/", 1)[0] if b"/" in tok else tok
    i = c.parse_int(head)
    if i is None:
        raise ModelFormatError(path, lineno, f"'{kw}' names vertex {c.show(tok)}, which is not a "
                                             f"whole number (expected i, i/t, i//n or i/t/n)")
    if i == 0:
        raise ModelFormatError(path, lineno, f"'{kw}' names vertex 0 (expected 1\u2013{have} or "
                                             f"-1\u2013-{have}: OBJ counts vertices from 1)")
    j = i - 1 if i > 0 else have + i
    if not 0 <= j < have:
        raise ModelFormatError(path, lineno, f"'{kw}' names vertex {i}, but only "
                                             f"{c.count(have, 'vertices')} "
                                             f"{'is' if have == 1 else 'are'} defined above "
                                             f"this line")
    return j


def _slow(text: bytes, runs: tuple[list, list], path: str, reading: c.Reading
          ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(vertices (n, 3), pairs (m, 2), face indices (t,), face sizes (f,)), line by line."""
    vertices: list[list[float | None]] = []
    pairs: list[tuple[int, int]] = []
    flat: list[int] = []
    counts: list[int] = []
    done_pairs: list[np.ndarray] = []            # arrays, before pairs and flat
    done_flat: list[np.ndarray] = []
    as_edges: list[int] = []                     # lines of two-vertex f statements
    for lineno, line in _logical_lines(text, runs):
        reading.row(lineno)
        long = len(line) > c.LONG_LINE
        if long:
            # split no further than a v needs; an f or l is read as a LongRow
            first = c.first_token(line)
            toks = line.split(None, 4) if first == b"v" else [first] if first else []
        else:
            toks = line.split()
        if not toks:
            continue
        kw = toks[0]
        if long and kw in (b"f", b"l"):
            done_pairs.append(np.array(pairs, dtype=np.int64).reshape(-1, 2))
            done_flat.append(np.array(flat, dtype=np.int64))
            pairs, flat = [], []
            refs, kw = _long_refs(line, kw, len(vertices), lineno, path, reading, as_edges)
            if kw == b"f":
                done_flat.append(refs)
                counts.append(len(refs))
                done_pairs.append(c.boundary_pairs(refs, [len(refs)]))
            else:
                done_pairs.append(np.stack([refs[:-1], refs[1:]], axis=1).astype(np.int64))
        elif kw == b"v":
            if len(toks) < 4:
                raise ModelFormatError(path, lineno, f"'v' has {len(toks) - 1} values "
                                                     f"(expected x y z, optionally followed by w or r g b)")
            xyz = []
            for axis, tok in zip("xyz", toks[1:4], strict=True):
                x, err = c.float_field(tok, f"vertex {len(vertices) + 1}: {axis}")
                if err:
                    raise ModelFormatError(path, lineno, err)
                xyz.append(x)
            vertices.append(xyz)
        elif kw in (b"f", b"l"):
            k = kw.decode()
            least = 3 if kw == b"f" else 2
            if kw == b"f" and len(toks) == 3:
                # exporters write an edge this way; most readers take it as one
                as_edges.append(lineno)
                kw = b"l"
            elif len(toks) - 1 < least:
                raise ModelFormatError(path, lineno, f"'{k}' lists {c.count(len(toks) - 1, 'vertices')} "
                                                     f"(expected at least {least})")
            ids = [_ref(t, len(vertices), lineno, path, k) for t in toks[1:]]
            if kw == b"f":
                flat.extend(ids)
                counts.append(len(ids))
                pairs.extend(zip(ids, ids[1:] + ids[:1], strict=True))
            else:
                pairs.extend(zip(ids, ids[1:], strict=False))   # a polyline: one pair fewer
    if as_edges:
        more = len(as_edges) - 1
        also = f", here and on {more} more {'line' if more == 1 else 'lines'}" if more else ""
        each = "each " if more else ""
        reading.note(as_edges[0], f"'f' lists only 2 vertices{also}: {each}read as an edge, "
                                  f"as 'l' would be")
    done_pairs.append(np.array(pairs, dtype=np.int64).reshape(-1, 2))
    done_flat.append(np.array(flat, dtype=np.int64))
    return (np.array(vertices, dtype=np.float64).reshape(-1, 3), np.concatenate(done_pairs),
            np.concatenate(done_flat).astype(np.int64), np.array(counts, dtype=np.int64))


def _long_refs(line: bytes, kw: bytes, have: int, lineno: int, path: str, reading: c.Reading,
               as_edges: list[int]) -> tuple[np.ndarray, bytes]:
    """(indices from 0 (k,), the statement read as) for an f or l statement on a line
    longer than LONG_LINE, checked in the order and with the messages of _slow."""
    row = c.LongRow(line, reading)
    row.next()                                  # the keyword
    n, k = row.count(), kw.decode()
    least = 3 if kw == b"f" else 2
    if kw == b"f" and n == 2:
        as_edges.append(lineno)
        kw = b"l"
    elif n < least:
        raise ModelFormatError(path, lineno, f"'{k}' lists {c.count(n, 'vertices')} "
                                             f"(expected at least {least})")

    def bulk(v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return np.where(v > 0, v - 1, have + v), (v != 0) & (v >= -have) & (v <= have)
    refs = row.ints(None, lambda tok: _ref(tok, have, lineno, path, k), bulk, _indices_only,
                    c.index_dtype(have))
    return refs, kw
