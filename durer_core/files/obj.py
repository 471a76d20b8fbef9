"""Wavefront OBJ, as Blender, MeshLab, CAD exporters and hand editors write it.

Read: `v x y z` (trailing w or r g b ignored), `f` with i, i/t, i//n, i/t/n and
negative (relative) indices, `l` polylines, a trailing backslash continuing a line,
the first `o` as the name.  Ignored: vt, vn, vp, g, s, usemtl, mtllib (never opened)
and any unknown statement.
"""

from __future__ import annotations

import re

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


def parse(data: bytes, path) -> tuple:
    """(vertices (n, 3) float64, edges (m, 2) int64, faces list of (k,) int64, name).

    edges: the `l` segments and the sides of the faces, each unordered pair once,
    in order of first appearance and oriented as first seen."""
    if data.startswith(c.BOM):
        data = data[len(c.BOM):]
    text = c.strip_comments(data)
    m = _NAME.search(b"\n" + text)
    name = m.group(1).strip(c.WHITESPACE).decode("utf-8", "replace") if m else ""
    got = _fast(text) if b"\\" not in text else None
    if got is None:
        got = _slow(text, path)
    vertices, pairs, face_flat, face_counts = got
    if len(vertices) == 0:
        raise ModelFormatError(path, c.last_line(text), "no vertices (expected 'v x y z' lines)")
    edges = c.union_edges(pairs, len(vertices))
    return vertices, edges, c.split_faces(face_flat, face_counts), name


# -- the fast path: all v, f and l statements at once -------------------------------
def _fast(text: bytes):
    t = b"\n" + text
    first = _FL.search(t)
    rest = {k: _STMT[k].findall(t) for k in (b"v", b"f", b"l")}
    if first is None or not (rest[b"f"] and rest[b"l"]) and not _STMT[b"v"].search(t, first.start()):
        # The usual file: every v before the first f or l, and faces or polylines
        # but not both, so statement order needs no bookkeeping.
        kinds = np.frombuffer(b"v" * len(rest[b"v"]) + b"f" * len(rest[b"f"]) + b"l" * len(rest[b"l"]),
                              dtype=np.uint8)
    else:
        found = _ANY.findall(t)
        kinds = np.frombuffer(b"".join(k for k, _ in found), dtype=np.uint8)
    rest = {k: b"\n".join(r) for k, r in rest.items()}
    is_v = kinds == ord("v")
    nv = int(is_v.sum())
    if nv == 0:
        return None
    parsed = c.fast_float_rows(rest[b"v"])
    if parsed is None:
        return None
    vals, counts = parsed
    if (counts < 3).any():
        return None
    idx = c.row_starts(counts)[:, None] + np.arange(3)
    vertices = vals[idx]
    if not (np.isfinite(vertices).all() and (np.abs(vertices) <= c.MAX_COORDINATE).all()):
        return None
    seen_before = np.cumsum(is_v)               # v statements up to each statement
    order = np.arange(len(kinds))
    pairs, keys = [], []
    face_flat, face_counts = np.zeros(0, np.int64), np.zeros(0, np.int64)
    for kw, least in ((b"f", 3), (b"l", 2)):
        sel = kinds == ord(kw)
        if not sel.any():
            continue
        refs_text = rest[kw]
        if b"/" in refs_text:
            # A token with no index ("/2") would vanish: leave it to the slow path.
            if refs_text.startswith(b"/") or any(w + b"/" in refs_text for w in _SEPARATORS):
                return None
            refs_text = _SLASHES.sub(b"", refs_text)
        parsed = c.fast_int_rows(refs_text)
        if parsed is None:
            return None
        refs, rc = parsed
        if (rc < least).any() or (refs == 0).any():
            return None
        have = np.repeat(seen_before[sel], rc)
        resolved = np.where(refs > 0, refs - 1, have + refs)
        if ((resolved < 0) | (resolved >= have)).any():
            return None
        seq = np.repeat(order[sel], rc)
        if kw == b"f":
            face_flat, face_counts = resolved, rc
            pairs.append(c.boundary_pairs(resolved, rc))
            keys.append(seq)
        else:
            last = c.row_starts(rc) + rc - 1     # no segment from a polyline's end onward
            ok = np.ones(len(resolved), dtype=bool)
            ok[last] = False
            pairs.append(np.stack([resolved[:-1], resolved[1:]], axis=1)[ok[:-1]])
            keys.append(seq[ok])
    if pairs:
        allp, allk = np.concatenate(pairs), np.concatenate(keys)
        allp = allp[np.argsort(allk, kind="stable")]
    else:
        allp = np.zeros((0, 2), np.int64)
    return vertices, allp, face_flat, face_counts


# -- the slow path: line by line; it defines what is accepted ----------------------
def _logical_lines(text: bytes):
    """(first physical line, content) with backslash continuations joined."""
    buf, start = [], None
    for k, raw in enumerate(text.split(b"\n"), start=1):
        stripped = raw.rstrip(b" \t\r\x0b\x0c")
        if start is None:
            start = k
        if stripped.endswith(b"\\"):
            buf.append(stripped[:-1] + b" ")
            continue
        buf.append(raw)
        yield start, b"".join(buf)
        buf, start = [], None
    if buf:
        yield start, b"".join(buf)


def _ref(tok: bytes, have: int, lineno: int, path, kw: str) -> int:
    head = tok.split(b"/", 1)[0]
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


def _slow(text: bytes, path):
    vertices, pairs, flat, counts = [], [], [], []
    for lineno, line in _logical_lines(text):
        toks = line.split()
        if not toks:
            continue
        kw = toks[0]
        if kw == b"v":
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
            if len(toks) - 1 < least:
                raise ModelFormatError(path, lineno, f"'{k}' lists {c.count(len(toks) - 1, 'vertices')} "
                                                     f"(expected at least {least})")
            refs = [_ref(t, len(vertices), lineno, path, k) for t in toks[1:]]
            if kw == b"f":
                flat.extend(refs)
                counts.append(len(refs))
                pairs.extend(zip(refs, refs[1:] + refs[:1], strict=True))
            else:
                pairs.extend(zip(refs, refs[1:], strict=False))   # a polyline: one pair fewer
    return (np.array(vertices, dtype=np.float64).reshape(-1, 3),
            np.array(pairs, dtype=np.int64).reshape(-1, 2),
            np.array(flat, dtype=np.int64), np.array(counts, dtype=np.int64))
