"""Pieces shared by the readers: tokens, numbers, bulk row parsing, edges.

Every reader has a slow path that walks the file line by line and is the
definition of what is accepted and what each error says, and a fast path that
parses regular rows with numpy.  The fast path returns None whenever the text
holds anything it might read differently (letters, nan, a lone sign, ...), and the
caller then runs the slow path, so both always agree (tests/core/test_files_fuzz.py
checks that they do).  np.fromstring needs whitespace between numbers ("1-2" is an
error, not two numbers), so each token gives exactly one value.

Regular expressions that scan a whole file start with a literal "\n" (searched
in b"\n" + text) rather than with (?m)^: re then skips ahead with a fast search
for the newline, several times quicker on big files.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable, Iterator

import numpy as np
from numpy.typing import ArrayLike, DTypeLike

from .._typing import PathLike, Progress
from ..model import MAX_COORDINATE, FaceRuns, Model
from ..progress import report
from .errors import FileNote, ModelFormatError

BOM = b"\xef\xbb\xbf"
#: bytes.split() splits on exactly these; the fast paths must agree with it.
WHITESPACE = b" \t\n\r\x0b\x0c"

#: A plain decimal number, as people and exporters write one: "-0.5", ".5", "2.5e3".
#: Stricter than float(), which also takes "1_000", "inf", "nan" and non-ASCII digits.
#: Each run of digits can be split only one way, and the quantifiers are possessive
#: (never give back what they took), so a match fails in time linear in the token:
#: the old "[0-9]+\.?[0-9]*" tried every split of a run of digits, quadratic in it.
DECIMAL = r"[+-]?+(?:[0-9]++(?:\.[0-9]*+)?+|\.[0-9]++)(?:[eE][+-]?+[0-9]++)?+"
_DECIMAL_TEXT = re.compile(DECIMAL)
# in files, nan and inf are read too, so that the caller can say "not finite"
_FLOAT = re.compile(DECIMAL.encode() + rb"|[+-]?(?:inf|infinity|nan)", re.IGNORECASE)
_INT = re.compile(rb"[+-]?+[0-9]++")
_COMMENT = re.compile(rb"#[^\n]*")
_FLOAT_CHARS = b"0123456789+-.eE" + WHITESPACE
_INT_CHARS = b"0123456789+-" + WHITESPACE
_LONE_SIGN = re.compile(rb"[+-](?![0-9])")
#: MAX_COORDINATE as people write it ("1e300", not Python's "1e+300").
MAX_TEXT = f"{MAX_COORDINATE:.0e}".replace("e+", "e")
_INT_SENTINEL = np.iinfo(np.int64).min
_INT_MAX = np.iinfo(np.int64).max


#: Row loops report progress (and may be cancelled) once per this many rows.
BATCH = 1 << 16
#: A line longer than this is never split into a list of all its tokens (a 100 MB
#: face would take 1.4 GB as bytes objects) but read as a LongRow, PIECE bytes at
#: a time, with a progress call after each piece.  The bulk paths leave files with
#: such lines to the line-by-line paths, which read them piece by piece.
LONG_LINE = 1 << 20
PIECE = 1 << 18


class Reading:
    """What one load gathers besides the model: the notes on what was tolerated, and
    the progress calls (done and total in bytes of the file; a reader that cannot
    tell how far it is repeats the last offset it knew)."""

    def __init__(self, path: PathLike, total: int = 0, progress: Progress = None) -> None:
        self.path = str(path)
        self.total = total
        self.progress = progress
        self.done = 0
        self.notes: list[FileNote] = []

    def note(self, line: int | None, message: str) -> None:
        self.notes.append(FileNote(self.path, line, message))

    def step(self, done: int | None = None) -> None:
        """Report `done` bytes read (None: no further than before); raises Cancelled."""
        if done is not None:
            self.done = max(self.done, min(int(done), self.total))
        report(self.progress, self.done, self.total)

    def row(self, r: int) -> None:
        """Called for row r of a loop: a progress call once every BATCH rows."""
        if r and not r % BATCH:
            self.step()


# -- words ------------------------------------------------------------------------
_SINGULAR = {"vertices": "vertex", "faces": "face", "edges": "edge", "lines": "line",
             "fields": "field", "rows": "row"}


def count(n: int, noun: str) -> str:
    """"1 vertex", "3 vertices": messages read as a person would write them."""
    return f"{n} {_SINGULAR.get(noun, noun) if n == 1 else noun}"


def vertex_span(n: int) -> str:
    """"8 vertices (0–7)", "1 vertex (0)", "0 vertices"."""
    if n == 0:
        return "0 vertices"
    return f"{count(n, 'vertices')} ({'0' if n == 1 else f'0–{n - 1}'})"


# -- text -------------------------------------------------------------------------
def as_text(data: bytes) -> bytes:
    """The text without a UTF-8 BOM and with every line ending in "\n": CRLF and a
    bare CR (classic Mac OS, Rhino) each end one line."""
    if data.startswith(BOM):
        data = data[len(BOM):]
    if b"\r" in data:
        data = data.replace(b"\r\n", b"\n").replace(b"\r", b"\n")
    return data


def strip_comments(data: bytes) -> bytes:
    """Blank out '#' to the end of each line, keeping the line count, so that any
    bytes (Latin-1, NUL, ...) are allowed inside comments."""
    return _COMMENT.sub(b"", data) if b"#" in data else data


def line_at(data: bytes, offset: int) -> int:
    """1-based number of the line holding data[offset]."""
    return data.count(b"\n", 0, offset) + 1


def last_line(data: bytes) -> int:
    """Number of the last line (a final newline does not start a new line)."""
    n = data.count(b"\n") + 1
    return n - 1 if data.endswith(b"\n") and n > 1 else n


def show(token: bytes, limit: int = 40) -> str:
    """A token quoted for a message: undecodable bytes and control characters as
    \\xNN escapes, long tokens shortened."""
    # Only the start is decoded: a character takes at most 4 bytes, so the first
    # limit + 1 characters of the whole come from its first 4 * (limit + 1) bytes.
    s = token[:4 * (limit + 1)].decode("utf-8", "backslashreplace")
    s = "".join(c if c.isprintable() else f"\\x{ord(c):02x}" for c in s)
    if len(s) > limit:
        s = s[:limit - 3] + "..."
    return f"'{s}'"


# -- numbers ----------------------------------------------------------------------
def parse_float(token: bytes) -> float | None:
    """A decimal number (as C, Python and every exporter write them; nan and inf
    included, so that the caller can say "not finite"), or None."""
    return float(token) if _FLOAT.fullmatch(token) else None


def parse_decimal(text: str) -> float:
    """The float a plain decimal number names, as the model files write them.

    Parameters
    ----------
    text : str
        Digits with an optional sign, point and exponent ("-1.5e3").

    Returns
    -------
    float

    Raises
    ------
    ValueError
        For anything else, "1_000", "1,000", "inf" and "nan" included.

    Examples
    --------
    >>> import durer_core as dc
    >>> dc.parse_decimal("-1.5e3")
    -1500.0
    """
    if not _DECIMAL_TEXT.fullmatch(text):
        raise ValueError(f"not a plain decimal number: {text!r}")
    return float(text)


#: More significant digits than any count or index can have (int64 has 19), and far
#: fewer than Python's limit on int(text) (4300 by default; never below 640).
LONG_DIGITS = 40


class LongInt(int):
    """An integer written with more than LONG_DIGITS significant digits.  Its value
    is ±10**LONG_DIGITS, beyond every range a reader checks, so that it is refused
    like any number out of range; str() gives its first digits and how many there
    are, since the whole would neither fit a message nor convert in linear time."""

    text: str

    def __new__(cls, sign: str, digits: bytes) -> LongInt:
        self = super().__new__(cls, int(sign + "1" + "0" * LONG_DIGITS))
        self.text = f"{sign}{digits[:20].decode()}... ({len(digits)} digits)"
        return self

    def __str__(self) -> str:
        return self.text

    __repr__ = __str__

    def __format__(self, spec: str) -> str:
        return self.text if not spec else super().__format__(spec)


def parse_int(token: bytes) -> int | None:
    """A decimal integer of any size (the caller checks the range; beyond LONG_DIGITS
    significant digits, a LongInt), or None."""
    if not _INT.fullmatch(token):
        return None
    sign = "-" if token[:1] == b"-" else ""
    digits = token.lstrip(b"+-").lstrip(b"0")
    if len(digits) > LONG_DIGITS:
        return LongInt(sign, digits)
    return int(sign + (digits.decode() or "0"))


def coordinate_problem(x: float, token: bytes = b"") -> str | None:
    """Why x (read from token) cannot be a coordinate, or None when it can."""
    if x != x or (abs(x) == float("inf") and b"n" in token.lower()):
        return "is not finite"
    if abs(x) > MAX_COORDINATE:            # 1e999 overflows to inf: also "beyond"
        return f"is beyond {MAX_TEXT} in magnitude"
    return None


def float_field(tok: bytes, what: str) -> tuple[float | None, str | None]:
    """(value, None) for a usable coordinate, else (None, the error message)."""
    x = parse_float(tok)
    if x is None:
        return None, f"{what} {show(tok)} is not a number (expected a decimal like -0.5 or 2.5e3)"
    problem = coordinate_problem(x, tok)
    if problem:
        return None, (f"{what} {show(tok)} {problem} (expected a finite number "
                      f"of magnitude at most {MAX_TEXT})")
    return x, None


# -- bulk parsing -----------------------------------------------------------------
def fast_float_rows(text: bytes) -> tuple[np.ndarray, np.ndarray] | None:
    """Parse every line of `text` as whitespace-separated decimal numbers.

    Returns (values (t,) float64, counts (L,) int64) where L is the number of lines
    (text.split(b"\\n")) and counts[i] the number of values on line i, or None when
    the text holds anything but plain decimals, or a line longer than LONG_LINE (then
    use the slow path).
    """
    # Anything but digits, signs, points, exponents and spaces (nan, inf, 1_0, 0x1)
    # is left to the slow path.  A lone sign fails fromstring for floats.
    if has_long_line(text) or text.translate(None, _FLOAT_CHARS):
        return None
    nlines = text.count(b"\n") + 1
    # A nan after each line marks where it ends; the text itself has no 'n'.
    marked = text.replace(b"\n", b" nan\n") + b" nan"
    try:
        vals = np.fromstring(marked, dtype=np.float64, sep=" ")
    except ValueError:
        return None
    ends = np.flatnonzero(np.isnan(vals))
    if len(ends) != nlines:
        return None
    counts = np.diff(ends, prepend=-1) - 1
    return vals[~np.isnan(vals)], counts


def fast_int_rows(text: bytes) -> tuple[np.ndarray, np.ndarray] | None:
    """As fast_float_rows for decimal integers: (values (t,) int64, counts (L,)) or
    None.  Integers beyond int64 also give None (the slow path reports them)."""
    # fromstring reads a lone "-" or "+" as 0: leave those to the slow path.
    if has_long_line(text) or text.translate(None, _INT_CHARS) or (
            (b"-" in text or b"+" in text) and _LONE_SIGN.search(text)):
        return None
    nlines = text.count(b"\n") + 1
    marked = text.replace(b"\n", b" %d\n" % _INT_SENTINEL) + b" %d" % _INT_SENTINEL
    try:
        vals = np.fromstring(marked, dtype=np.int64, sep=" ")
    except ValueError:
        return None
    # fromstring saturates what does not fit, so the extremes are ambiguous.
    is_end = vals == _INT_SENTINEL
    ends = np.flatnonzero(is_end)
    if len(ends) != nlines or (vals == _INT_MAX).any():
        return None
    counts = np.diff(ends, prepend=-1) - 1
    return vals[~is_end], counts


def has_long_line(text: bytes) -> bool:
    """Whether some line of `text` is longer than LONG_LINE bytes."""
    limit = LONG_LINE
    if len(text) <= limit:
        return False
    a = np.frombuffer(text, np.uint8)
    last, step = -1, 1 << 20        # the newline before the current line; 1 MB at a time
    for start in range(0, len(a), step):
        nl = np.flatnonzero(a[start:start + step] == 10) + start
        if len(nl):
            if nl[0] - last - 1 > limit or (np.diff(nl) > limit + 1).any():
                return True
            last = int(nl[-1])
        elif min(start + step, len(a)) - last - 1 > limit:
            return True
    return len(a) - last - 1 > limit


def row_starts(counts: np.ndarray | list[int]) -> np.ndarray:
    """(L,) int64: offset of each row's first value in the flat array."""
    counts = np.asarray(counts, dtype=np.int64)
    return np.cumsum(counts) - counts


# -- edges and faces --------------------------------------------------------------
def boundary_pairs(flat: np.ndarray, counts: np.ndarray | list[int]) -> np.ndarray:
    """(sum(counts), 2) int64: the sides of polygons given as one flat (t,) array
    of vertex indices and (f,) sizes, in order: (v0,v1), (v1,v2), ..., (vk,v0)."""
    flat = np.asarray(flat, dtype=np.int64)
    if len(flat) == 0:
        return np.zeros((0, 2), dtype=np.int64)
    starts = row_starts(counts)
    nxt = np.roll(flat, -1)
    nxt[starts + counts - 1] = flat[starts]
    return np.stack([flat, nxt], axis=1)


def union_edges(pairs: np.ndarray, n_vertices: int) -> np.ndarray:
    """(k, 2) int64: each unordered pair of `pairs` (m, 2) once, in order of first
    appearance and oriented as first seen; pairs joining a vertex to itself (the
    zero-length side of a degenerate face) are dropped."""
    pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
    pairs = pairs[pairs[:, 0] != pairs[:, 1]]
    if len(pairs) == 0:
        return pairs
    key = pairs.min(axis=1) * np.int64(max(n_vertices, 1)) + pairs.max(axis=1)
    _, first = np.unique(key, return_index=True)
    return pairs[np.sort(first)]


def split_faces(flat: np.ndarray, counts: np.ndarray) -> FaceRuns:
    """The flat (t,) index array as a sequence of one (k,) array per face, which the
    Model checks in bulk."""
    return FaceRuns(np.asarray(flat, dtype=np.int64), counts)


def make_model(path: PathLike, vertices: ArrayLike, edges: ArrayLike, faces: Iterable[ArrayLike] | None,
               name: str) -> Model:
    """Build the Model from arrays the reader has already validated line by line.
    Model checks again; should it still object, that is reported as a format error
    rather than leaking a bare ValueError."""
    try:
        return Model(vertices, edges, faces, name)
    except ValueError as e:
        raise ModelFormatError(path, None, str(e)) from None


# -- long lines -------------------------------------------------------------------
_WS_BYTE = np.zeros(256, dtype=bool)
_WS_BYTE[list(WHITESPACE)] = True
_TOKEN = re.compile(rb"[ \t\n\r\x0b\x0c]*+([^ \t\n\r\x0b\x0c]++)")
_SPACE = re.compile(rb"[ \t\n\r\x0b\x0c]")


def _token_bounds(piece: bytes) -> tuple[np.ndarray, np.ndarray]:
    """(starts, ends): the offsets where each token of `piece` starts and ends."""
    ws = _WS_BYTE[np.frombuffer(piece, np.uint8)]
    if not len(ws):
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    # tokens start and end where whitespace stops and resumes, so these alternate
    change = np.flatnonzero(ws[1:] != ws[:-1]) + 1
    change = np.concatenate(([0] if not ws[0] else [], change, [len(ws)] if not ws[-1] else []))
    change = change.astype(np.int64)
    return change[0::2], change[1::2]


def index_dtype(n: int) -> type[np.unsignedinteger] | type[np.int64]:
    """The narrowest unsigned type that holds 0..n-1: a long row's indices are kept
    in it while the row is read, so that they take no more room than its text (a
    token of an index below 256 takes at least 2 bytes, below 65 536 at least 2, ...)."""
    for t in (np.uint8, np.uint16, np.uint32):
        if n <= np.iinfo(t).max + 1:
            return t
    return np.int64


def narrow(values: np.ndarray) -> np.ndarray:
    """Integers none of which is negative in the narrowest unsigned type that holds
    them (as index_dtype); others (negative, or beyond int64: objects) as they are."""
    if values.dtype.kind not in "iu" or not len(values) or values.min() < 0:
        return values
    return values.astype(index_dtype(int(values.max()) + 1))


def first_token(line: bytes) -> bytes | None:
    """The line's first token (None for a blank line), without splitting the rest."""
    m = _TOKEN.match(line)
    return m.group(1) if m else None


class LongRow:
    """The tokens of one long line (longer than LONG_LINE), taken from the front:
    one at a time, or many at once in pieces of about PIECE bytes with a progress
    call after each, so that no list of all its tokens is ever made."""

    def __init__(self, line: bytes, reading: Reading) -> None:
        self.line, self.pos, self.reading = line, 0, reading
        self.base = reading.done      # about where the line starts in the file

    def next(self) -> bytes | None:
        """The next token, or None at the end of the line."""
        m = _TOKEN.match(self.line, self.pos)
        if m is None:
            self.pos = len(self.line)
            return None
        self.pos = m.end()
        return m.group(1)

    def _pieces(self, n: int | None) -> Iterator[bytes]:
        """The text of the next n tokens (all that are left when n is None), a piece
        at a time; pos moves past each piece as it is given."""
        line, left = self.line, n
        while self.pos < len(line) and (left is None or left > 0):
            end = len(line)
            if self.pos + PIECE < end:
                m = _SPACE.search(line, self.pos + PIECE)     # a token is never cut
                end = m.start() if m else end
            piece = line[self.pos:end]
            if left is not None:
                starts, ends = _token_bounds(piece)
                if len(starts) > left:
                    end = self.pos + int(ends[left - 1])
                    piece = piece[:int(ends[left - 1])]
                left -= min(len(starts), left)
            self.pos = end
            yield piece
            self.reading.step(self.base + end)

    def count(self, n: int | None = None) -> int:
        """How many tokens follow (at most n), without taking them."""
        pos, got = self.pos, 0
        for piece in self._pieces(n):
            got += len(_token_bounds(piece)[0])
        self.pos = pos
        return got

    def skip(self, n: int) -> int:
        """Take the next n tokens unread; returns how many there were (n or fewer)."""
        return sum(len(_token_bounds(piece)[0]) for piece in self._pieces(n))

    def ints(self, n: int | None, check: Callable[[bytes], int],
             bulk: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]],
             prepare: Callable[[bytes], bytes | None] | None = None,
             dtype: DTypeLike | None = np.int64) -> np.ndarray:
        """The next n tokens (all that are left when n is None) as check(token) -> int
        reads each one, raising for a bad one: check is the definition.

        Each piece is first parsed in bulk: bulk(values (k,) int64) gives (what check
        would give for each, (k,) bool: which check would accept), and the first that
        check would refuse is handed to it.  prepare(text), if given, rewrites a piece
        for the bulk parse (None: do not try).  Where the bulk parse declines (a
        letter, a lone sign, a number beyond int64), the piece goes token by token."""
        out = []
        for piece in self._pieces(n):
            text = piece if prepare is None else prepare(piece)
            parsed = None if text is None else fast_int_rows(text)
            vals: np.ndarray | list[int] | None = None
            if parsed is not None:
                vals, ok = bulk(parsed[0])
                if not ok.all():
                    check(piece.split()[int(np.argmin(ok))])    # raises, as a rule
                    vals = None
            if vals is None:
                vals = [check(tok) for tok in piece.split()]
            out.append(np.asarray(vals, dtype=dtype) if dtype is not None else narrow(np.asarray(vals)))
        return np.concatenate(out) if out else np.zeros(0, dtype or np.uint8)

    def blank(self) -> bool:
        """Whether nothing but whitespace is left."""
        return _TOKEN.match(self.line, self.pos) is None
