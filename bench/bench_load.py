"""How long load_model takes on big files (run: .venv/bin/python bench/bench_load.py).

Generates, in a temporary directory, files with about 1e6 edges:
  tagged    a .durer file: a vertTable and a 1e6-row edgeTable
  obj-l     an OBJ wireframe: v lines and 1e6 two-point `l` lines
  obj-quads an OBJ quad grid as Blender writes it (v, vt, vn, f i/t/n), ~1e6 edges
and prints the best of three load times.  The target is 2 s for the first two.
Nothing is committed: the files are made afresh each run.

Then the hostile files of issue 20 (`--only hostile` or `--only long` runs just those):
  families  a 1 MB token of each adversarial family (long digit runs, signs, points,
            exponents, letters) at each place a number is read, in every format, and a
            PLY header of 60 000 elements: each read or refused well under a second
  long      a line of --mb MB (100) in each format (an OBJ `f`, an OFF face, a tagged
            faceTable row, an ASCII PLY face, each refused at its end; a PLY comment;
            20 M backslash continuations), against an ordinary file of the same format
            holding the same indices one face a line: at most 3 times its time per byte
CPU time of this process (time.process_time), so that a busy machine counts less.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
import durer_core as dc  # noqa: E402
from durer_core.files import READERS, parse_bytes  # noqa: E402

EDGES = 1_000_000


def _vertices(n, rng):
    v = rng.uniform(-1, 1, (n, 3))
    v[:, 2] += 3.0
    return v


def write_tagged(path, rng):
    n = EDGES // 2
    v = _vertices(n, rng)
    e = np.stack([np.arange(EDGES) % n, (np.arange(EDGES) * 7 + 1) % n], axis=1)
    e[e[:, 0] == e[:, 1], 1] += 1
    e %= n
    dc.save_model(dc.Model(v, e, name="bench"), path)


def write_obj_lines(path, rng):
    n = EDGES // 2
    v = _vertices(n, rng)
    a = np.arange(EDGES) % n
    b = (a * 7 + 1 + np.arange(EDGES) // n) % n
    b[a == b] = (b[a == b] + 1) % n
    with open(path, "w") as f:
        f.write("# wireframe\no bench\n")
        f.writelines(f"v {x!r} {y!r} {z!r}\n" for x, y, z in v.tolist())
        f.writelines(f"l {i + 1} {j + 1}\n" for i, j in zip(a.tolist(), b.tolist(), strict=True))


def write_obj_quads(path, rng):
    k = int(np.sqrt(EDGES / 2)) + 1         # k x k vertices: 2 k (k - 1) edges
    xs, ys = np.meshgrid(np.linspace(-1, 1, k), np.linspace(-1, 1, k))
    with open(path, "w") as f:
        f.write("# Blender 4.1\nmtllib grid.mtl\no Grid\n")
        f.writelines(f"v {x:.6f} {y:.6f} 3.000000\n" for x, y in zip(xs.ravel(), ys.ravel(), strict=True))
        f.write("vn -0.0000 -0.0000 1.0000\nvt 0.5 0.5\ns 0\nusemtl Material\n")
        for r in range(k - 1):
            base = r * k
            f.writelines(f"f {base + c + 1}/1/1 {base + c + 2}/1/1 {base + c + k + 2}/1/1 "
                         f"{base + c + k + 1}/1/1\n" for c in range(k - 1))


def best_of(fn, repeat=3):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t)
    return min(times), result


def ordinary():
    rng = np.random.default_rng(1)
    rows = []
    with tempfile.TemporaryDirectory() as d:
        for label, ext, writer in (("tagged", ".durer", write_tagged),
                                   ("obj-l", ".obj", write_obj_lines),
                                   ("obj-quads", ".obj", write_obj_quads)):
            path = os.path.join(d, label + ext)
            writer(path, rng)
            size = os.path.getsize(path)
            data = open(path, "rb").read()
            parse_t, parsed = best_of(lambda data=data, ext=ext, path=path: READERS[ext](data, path))
            total_t, m = best_of(lambda path=path: dc.load_model(path))
            rows.append((label, size / 1e6, len(m.vertices), len(m.edges), len(m.faces),
                         parse_t, total_t))
    print(f"{'file':<10} {'MB':>6} {'vertices':>9} {'edges':>9} {'faces':>8} "
          f"{'parse s':>8} {'load s':>7}")
    for label, mb, nv, ne, nf, p, t in rows:
        verdict = "met" if t <= 2.0 else "MISSED"
        print(f"{label:<10} {mb:6.1f} {nv:9d} {ne:9d} {nf:8d} {p:8.2f} {t:7.2f}  "
              f"<= 2 s {verdict}")
    print("parse = reading and checking the file; load = parse + building the Model "
          "(best of three each, so load can come out below parse).  Target: 2 s.")


# -- issue 20: hostile files ----------------------------------------------------------
def cpu_time(data: bytes, ext: str, repeat: int = 1) -> tuple[float, str]:
    """(least CPU seconds of `repeat` parses, "model" or the start of the message)."""
    best, out = float("inf"), ""
    for _ in range(repeat):
        t = time.process_time()
        try:
            parse_bytes(data, ext, "h" + ext)
            out = "model"
        except dc.ModelFormatError as e:
            out = e.reason[:50]
        best = min(best, time.process_time() - t)
    return best, out


def families():
    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests", "core"))
    from test_files_hostile import FAMILIES, PLACES, ply_header_of_empty_elements
    worst = (0.0, "")
    for place, (ext, make) in PLACES.items():
        times = []
        for name, family in FAMILIES.items():
            t, _ = cpu_time(make(family(1 << 20)), ext, repeat=3)
            times.append(t)
            worst = max(worst, (t, f"{place} / {name}"))
        print(f"{place:<14} 1 MB tokens, {len(FAMILIES)} families: slowest {max(times) * 1e3:6.1f} ms, "
              f"median {sorted(times)[len(times) // 2] * 1e3:6.1f} ms")
    data = ply_header_of_empty_elements(60_000)
    t, _ = cpu_time(data, ".ply", repeat=3)
    print(f"{'ply header':<14} 60 000 empty elements ({len(data) / 1e6:.1f} MB): {t * 1e3:6.1f} ms")
    worst = max(worst, (t, "ply header"))
    print(f"slowest of all: {worst[0] * 1e3:.1f} ms ({worst[1]}); "
          f"target: well under 1 s  {'met' if worst[0] < 0.5 else 'MISSED'}")


def _quads(n_bytes: int, slashes: bool):
    """(vertex lines, quad index rows (q, 4) from 0) over a 300 x 300 grid, about
    n_bytes of indices when written one token each."""
    k = 300
    verts = b"".join(b"v %d %d 3\n" % (i % k, i // k) for i in range(k * k))
    r, c = np.divmod(np.arange((k - 1) * (k - 1)), k - 1)
    base = r * k + c
    quads = np.stack([base, base + 1, base + k + 1, base + k], axis=1)
    per_quad = 4 * (6 + (4 if slashes else 0))        # about the bytes of one quad's tokens
    reps = max(1, n_bytes // (per_quad * len(quads)))
    return verts, np.tile(quads, (reps, 1)), k * k


def _tokens(rows: np.ndarray, one: bool, suffix: bytes = b"") -> list[bytes]:
    """Each row's indices as text (from 1 when `one`), a row per item."""
    add = 1 if one else 0
    fmt = b" ".join([b"%d" + suffix] * rows.shape[1])
    return [fmt % tuple(q) for q in (rows + add).tolist()]


def long_lines(mb: int):
    n_bytes = mb << 20
    verts, quads, nv = _quads(n_bytes, slashes=True)
    obj_rows = _tokens(quads, True, b"/1/1")
    cases = []
    # OBJ: one face a line, against all of them on one line, refused by a last 0
    cases.append(("obj f", ".obj", verts + b"".join(b"f " + t + b"\n" for t in obj_rows),
                  verts + b"f " + b" ".join(obj_rows) + b" 0\n"))
    del obj_rows
    rows = _tokens(quads, False)
    xyz = b"".join(b"%d %d 3\n" % (i % 300, i // 300) for i in range(nv))
    off_head = b"OFF\n%d %d 0\n" % (nv, len(quads))
    cases.append(("off face", ".off", off_head + xyz + b"".join(b"4 " + t + b"\n" for t in rows),
                  b"OFF\n%d 1 0\n" % nv + xyz + b"%d " % (4 * len(quads) + 1) + b" ".join(rows)
                  + b" %d\n" % nv))
    tag_v = b"vertTable:\n" + b"".join(b"%d %d %d 3\n" % (i, i % 300, i // 300) for i in range(nv))
    cases.append(("tagged face", ".durer",
                  tag_v + b"faceTable:\n" + b"".join(b"%d " % j + t + b"\n" for j, t in enumerate(rows)),
                  tag_v + b"faceTable:\n0 " + b" ".join(rows) + b" %d\n" % nv))
    ply_head = (b"ply\nformat ascii 1.0\n%belement vertex %d\nproperty float x\nproperty float y\n"
                b"property float z\nelement face %d\nproperty list uint int vertex_indices\nend_header\n")
    cases.append(("ply face", ".ply", ply_head % (b"", nv, len(quads)) + xyz
                  + b"".join(b"4 " + t + b"\n" for t in rows),
                  ply_head % (b"", nv, 1) + xyz + b"%d " % (4 * len(quads) + 1) + b" ".join(rows)
                  + b" %d\n" % nv))
    del rows
    print(f"{'line':<22} {'MB':>6} {'s':>7} {'s/MB':>7}   {'ordinary':<9} {'MB':>6} {'s/MB':>7}"
          f"  ratio  (<= 3)")
    for label, ext, plain, long in cases:
        t0, out0 = cpu_time(plain, ext)
        t1, out1 = cpu_time(long, ext)
        _row(label + ", refused", long, t1, plain, t0, out1)
    # read, not refused: a PLY comment and 20 M continuations, against the ordinary files
    plain_ply = cases[3][2]
    t0, _ = cpu_time(plain_ply, ".ply")
    comment = (ply_head % (b"comment" + b" a" * (n_bytes // 2) + b"\n", 3, 1)
               + b"0 0 1\n1 0 1\n0 1 1\n3 0 1 2\n")
    t1, out1 = cpu_time(comment, ".ply")
    _row("ply comment", comment, t1, plain_ply, t0, out1)
    plain_obj = cases[0][2]
    t0, _ = cpu_time(plain_obj, ".obj")
    cont = b"v 0 0 1\nv 1 0 1\nv 0 1 1\nf 1 2 3" + b" \\\n" * 20_000_000 + b"\n"
    t1, out1 = cpu_time(cont, ".obj")
    _row("obj 20 M continuations", cont, t1, plain_obj, t0, out1)
    print("ordinary: the same indices one face a line, read (a Model built); "
          "CPU time of one parse each")


def _row(label, long, t1, plain, t0, out):
    per1, per0 = t1 / len(long) * 2 ** 20, t0 / len(plain) * 2 ** 20
    ratio = per1 / per0
    print(f"{label:<22} {len(long) / 2 ** 20:6.1f} {t1:7.2f} {per1:7.4f}   {'':<9} "
          f"{len(plain) / 2 ** 20:6.1f} {per0:7.4f}  {ratio:5.2f}  {'met' if ratio <= 3 else 'MISSED'}"
          f"  ({out})")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--only", choices=["ordinary", "hostile", "long"],
                    help="run one part: the 1e6-edge files, the adversarial families, or the long lines")
    ap.add_argument("--mb", type=int, default=100, help="size of the long lines (default 100)")
    args = ap.parse_args(argv)
    print(f"{os.cpu_count()} CPUs, numpy {np.__version__}, Python {sys.version.split()[0]}")
    if args.only in (None, "ordinary"):
        ordinary()
    if args.only in (None, "hostile"):
        families()
    if args.only in (None, "long"):
        long_lines(args.mb)


if __name__ == "__main__":
    main()
