"""The window at 1e3 ... 1e6 edges: open, a rotate click, a hover, a repaint, peak RSS.

    .venv/bin/python bench/bench_window.py [--sizes 1000,10000,100000,1000000] [--only play]

Each cell runs in a process of its own (offscreen, a 1200 x 900 window at Fit), so one
cell's memory cannot leak into the next; a cell that takes longer than 60 s is killed
and reported as skipped.  Scenes come from models/generate.py: the wavy grid (mesh
order) and the bowl of spaghetti.  Beside each click, the floor in the same process:
the same model turned by 0.05 rad (Model.rotated), dc.render, and one drawLines of the
segments with a 1 px antialiased cosmetic pen into a white image of the viewport's
size.  `old` is the per-item canvas this project had at first (one QGraphicsItem per dot
and segment, as revision ad98457 drew), rebuilt in bench/item_canvas.py, as an anchor;
`halo` is the array layer with View > Haloed
lines on (Exercise 3.4): each click also sorts the segments by depth and paints halo
and line slice by slice; `room` shows the room beside the picture (each click also
makes the room's pictures and repaints the room view).  Then Play (`--only play` runs
that table alone): a frame of the full picture and one of the fast look while moving
(View > Fast look while moving), in turns in one process, a row per scene and size,
in wall-clock time and in CPU time (every thread's: on a loaded machine the wall clock
counts the other processes' turns too).  And haloed lines against the plain picture
(`--only halo`): rotate clicks and repaints with halos off and on, in turns in one
process, with the peak RSS.  Then Show the room (`--only room`): the plain window and
the room beside it, a click's GUI stalls and the GUI thread's own CPU time, showing the
room, dragging in it.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
TIMEOUT_S = 60


def timed_click(w) -> float:
    """Seconds from a Rotate click to the painted frame: each view painted once.  The
    paper's repaint() flushes the whole window's dirty region, the room view's too
    (as the event loop's one update does), so the room view is repainted only when
    that did not paint it (before, it was painted twice a click, the second time
    for nothing)."""
    import time
    t = time.perf_counter()
    w.rotate_step(+1)
    room = w.room_panel.shown()
    seen = _Paints(w.room_view.viewport()) if room else None
    w.paper.viewport().repaint()
    if seen is not None:
        seen.stop()
        if not seen.count:
            w.room_view.viewport().repaint()
    return time.perf_counter() - t


def _Paints(widget):
    """Counts the paint events `widget` gets until stop() (an event filter)."""
    from PySide6.QtCore import QEvent, QObject

    class Paints(QObject):
        def __init__(self):
            super().__init__()
            self.count = 0
            widget.installEventFilter(self)

        def eventFilter(self, obj, event) -> bool:
            if event.type() == QEvent.Type.Paint:
                self.count += 1
            return False

        def stop(self) -> None:
            widget.removeEventFilter(self)
    return Paints()


def timed_hovers(w, n: int = 20) -> list[float]:
    """Seconds of n hovers at segments' midpoints (the first builds the index)."""
    import time

    import numpy as np
    from PySide6.QtCore import QPointF
    d = w.current_drawing()
    times = []
    for k in np.random.default_rng(0).integers(0, max(1, len(d.segments)), n):
        q = QPointF(*d.segments[k].mean(axis=0)) if len(d.segments) else QPointF(50, 50)
        t = time.perf_counter()
        w.paper.item_tooltip_at(q)
        times.append(time.perf_counter() - t)
    return times


def cell(kind: str, edges: int, layer: str) -> dict:
    """Run in the cell's own process: returns the measurements."""
    import resource
    import time

    os.environ["QT_QPA_PLATFORM"] = "offscreen"
    sys.path.insert(0, ROOT)
    sys.path.insert(0, os.path.join(ROOT, "models"))
    import generate
    import numpy as np
    import shiboken6
    from PySide6.QtCore import QLineF
    from PySide6.QtGui import QColor, QImage, QPainter, QPen, QTransform
    from PySide6.QtWidgets import QApplication

    import durer_core as dc
    from app import graphpaper
    from app.window import MainWindow

    app = QApplication.instance() or QApplication([])
    m = getattr(generate, kind)(edges)
    if layer == "old":
        sys.path.insert(0, HERE)
        import item_canvas
        graphpaper.ArrayLayer = item_canvas.ItemCanvas
    t = time.perf_counter()
    w = MainWindow.from_model(m)
    w.resize(1200, 900)
    w.show()
    app.processEvents()
    if layer == "halo":
        w.controller.set_option("halo", True)
    shown_stall = 0.0
    if layer == "room":                 # View > Show the room beside the picture
        with _Stall() as s:
            w.controller.set_option("room", True)
            app.processEvents()
        shown_stall = s.longest
    w.paper.fit_picture()
    w.paper.viewport().repaint()
    opened = time.perf_counter() - t

    clicks, floors = [], []
    stall = _Stall()
    vp = w.paper.viewport().size()
    transform = w.paper.viewportTransform()
    pen = QPen(QColor("seagreen"), 1.0)
    pen.setCosmetic(True)
    shown = w.controller.shown
    for _ in range(10):
        with stall:
            clicks.append(timed_click(w))
        t = time.perf_counter()
        shown = shown.rotated("xy", 0.05)
        d = dc.render(shown)
        img = QImage(vp, QImage.Format.Format_ARGB32_Premultiplied)
        img.fill(0xFFFFFFFF)
        p = QPainter(img)
        p.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        p.setTransform(QTransform(transform))
        p.setPen(pen)
        lines = np.ascontiguousarray(d.segments)
        if len(lines):
            p.drawLines(shiboken6.wrapInstance(lines.ctypes.data, QLineF), len(lines))
        p.end()
        floors.append(time.perf_counter() - t)
    hovers = timed_hovers(w)
    t = time.perf_counter()
    w.paper.viewport().repaint()
    repaint = time.perf_counter() - t
    return {"edges": len(m.edges), "open_s": opened,
            "click_ms": 1e3 * float(np.median(clicks)), "floor_ms": 1e3 * float(np.median(floors)),
            "hover_ms": 1e3 * float(np.median(hovers)), "first_hover_ms": 1e3 * hovers[0],
            "repaint_ms": 1e3 * repaint, "stall_ms": 1e3 * stall.longest,
            "show_stall_ms": 1e3 * shown_stall,
            "rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}


class _Stall:
    """The longest stretch the GUI thread went without running its event loop while
    inside the block (a 1 ms timer's longest gap): what a user waits for a menu."""

    def __init__(self):
        from PySide6.QtCore import QTimer
        self.longest, self._last = 0.0, None
        self._timer = QTimer()
        self._timer.setInterval(1)
        self._timer.timeout.connect(self._tick)

    def _tick(self) -> None:
        import time
        now = time.perf_counter()
        if self._last is not None:
            self.longest = max(self.longest, now - self._last)
        self._last = now

    def __enter__(self):
        import time
        self._last = time.perf_counter()
        self._timer.start()
        return self

    def __exit__(self, *exc):
        self._tick()
        self._timer.stop()
        self._last = None


def _fitted_window(kind: str, edges: int):
    """(app, window) in the cell's own process: generate.KIND(edges) shown offscreen at
    1200 x 900, the paper fitted and painted once, as the room, Play and halo cells
    start."""
    os.environ["QT_QPA_PLATFORM"] = "offscreen"
    sys.path.insert(0, ROOT)
    sys.path.insert(0, os.path.join(ROOT, "models"))
    import generate
    from PySide6.QtWidgets import QApplication

    from app.window import MainWindow

    app = QApplication.instance() or QApplication([])
    w = MainWindow.from_model(getattr(generate, kind)(edges))
    w.resize(1200, 900)
    w.show()
    app.processEvents()
    w.paper.fit_picture()
    w.paper.viewport().repaint()
    return app, w


def room_cell(kind: str, edges: int, layer: str) -> dict:
    """In the cell's own process, the room's table (issue 23): the window at Fit, with
    View > Show the room coming on when layer is "room" (its longest GUI stall, and
    the GUI thread's CPU time for it), 10 rotate clicks (each: the median, the longest
    stall, the GUI thread's CPU seconds), 10 drags in the room, peak RSS.  The GUI
    thread's CPU time (time.thread_time) is what it worked, whatever else the machine
    runs; a stall is wall clock, and grows with the load."""
    import resource
    import time

    import numpy as np

    app, w = _fitted_window(kind, edges)
    out: dict = {"edges": len(w.controller.shown.edges), "show_stall_ms": 0.0,
                 "show_cpu_ms": 0.0, "drag_ms": 0.0, "drag_cpu_ms": 0.0}
    if layer == "room":
        cpu = time.thread_time()
        with _Stall() as s:
            w.controller.set_option("room", True)
            app.processEvents()
        out["show_stall_ms"] = 1e3 * s.longest
        out["show_cpu_ms"] = 1e3 * (time.thread_time() - cpu)
    clicks, cpus, stalls, work = [], [], [], []
    for _ in range(10):
        cpu, every = time.thread_time(), time.process_time()
        with _Stall() as s:
            clicks.append(timed_click(w))
        cpus.append(time.thread_time() - cpu)
        work.append(time.process_time() - every)      # the worker's too
        stalls.append(s.longest)
    if layer == "room":
        drags, drag_cpus = [], []
        for k in range(10):
            cpu, t = time.thread_time(), time.perf_counter()
            w.room_panel.orbit(4.0 if k % 2 else -4.0, 1.0)
            w.room_view.viewport().repaint()
            drags.append(time.perf_counter() - t)
            drag_cpus.append(time.thread_time() - cpu)
        out["drag_ms"] = 1e3 * float(np.median(drags))
        out["drag_cpu_ms"] = 1e3 * float(np.median(drag_cpus))
    out.update(click_ms=1e3 * float(np.median(clicks)), click_cpu_ms=1e3 * float(np.median(cpus)),
               click_all_cpu_ms=1e3 * float(np.median(work)),
               stall_ms=1e3 * max(stalls),
               rss_mb=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)
    return out


def room_table(sizes) -> None:
    """Show the room beside the plain window, a pair of rows per scene and size, with
    the GUI thread's longest stalls and its own CPU time (issue 23's targets)."""
    print("\n## Show the room: the plain window and the room beside it (medians of 10 "
          "clicks; stall: the GUI thread's longest gap, wall clock; GUI CPU: its own "
          "time, time.thread_time)\n")
    print("| scene | canvas | edges | rotate click | room / plain | CPU a click (room / plain) "
          "| GUI CPU a click | longest stall (clicks) | longest stall (show) | GUI CPU (show) "
          "| drag in the room (GUI CPU) | peak RSS |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for kind in ("grid", "bowl"):
        for n in sizes:
            plain = None
            for layer in ("new", "room"):
                cmd = [sys.executable, os.path.abspath(__file__), "--room-cell", kind, str(n),
                       layer]
                try:
                    out = subprocess.run(cmd, capture_output=True, text=True,
                                         timeout=2 * TIMEOUT_S, check=True).stdout
                    r = json.loads(out.strip().splitlines()[-1])
                except subprocess.TimeoutExpired:
                    print(f"| {kind} | {layer} | {n:,} | skipped: over {2 * TIMEOUT_S} s "
                          "| | | | | | | | |", flush=True)
                    continue
                except subprocess.CalledProcessError as e:
                    print(f"| {kind} | {layer} | {n:,} | failed: {e.stderr.strip()[-80:]} "
                          "| | | | | | | | |", flush=True)
                    continue
                if layer == "new":
                    plain = r
                room = layer == "room"
                ratio = f"{r['click_ms'] / plain['click_ms']:.2f}x" if plain and room else ""
                cpu = f"{r['click_all_cpu_ms']:.0f} ms"
                if plain and room:
                    cpu += f" ({r['click_all_cpu_ms'] / plain['click_all_cpu_ms']:.2f}x)"
                print(f"| {kind} | {layer} | {r['edges']:,} | {r['click_ms']:.0f} ms | {ratio} "
                      f"| {cpu} | {r['click_cpu_ms']:.0f} ms | {r['stall_ms']:.0f} ms | "
                      + (f"{r['show_stall_ms']:.0f} ms | {r['show_cpu_ms']:.0f} ms | "
                         f"{r['drag_ms']:.0f} ms ({r['drag_cpu_ms']:.0f} ms) | " if room
                         else "| | | ")
                      + f"{r['rss_mb']:.0f} MB |", flush=True)


def file_cell(path: str) -> dict:
    """In the cell's own process: the whole app's sequence start -> open the file (on
    the worker, as File > Open does) -> 10 rotate clicks -> 20 hovers, and its peak RSS."""
    import resource
    import time

    os.environ["QT_QPA_PLATFORM"] = "offscreen"
    sys.path.insert(0, ROOT)
    import numpy as np
    from PySide6.QtWidgets import QApplication

    from app.window import MainWindow
    app = QApplication.instance() or QApplication([])
    w = MainWindow(persist=False)
    w.resize(1200, 900)
    w.show()
    app.processEvents()
    t = time.perf_counter()
    assert w.open_model(path)
    w.paper.viewport().repaint()
    opened = time.perf_counter() - t
    clicks = [timed_click(w) for _ in range(10)]
    hovers = timed_hovers(w)
    return {"edges": len(w.controller.shown.edges), "faces": len(w.controller.shown.faces),
            "open_s": opened, "click_ms": 1e3 * float(np.median(clicks)),
            "hover_ms": 1e3 * float(np.median(hovers)), "first_hover_ms": 1e3 * hovers[0],
            "rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}


def files_table() -> None:
    """The 1e6-edge grid as a tagged file, and bench_load's Blender-style quad OBJ."""
    import tempfile

    import numpy as np
    sys.path.insert(0, os.path.join(ROOT, "models"))
    import bench_load
    import generate

    import durer_core as dc
    print("\n## The whole app on a 1e6-edge file: open, 10 rotate clicks, 20 hovers\n")
    print("| file | edges | faces | open (worker) | rotate click | hover (first) | peak RSS |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    with tempfile.TemporaryDirectory() as folder:
        grid = os.path.join(folder, "grid.durer")
        dc.save_model(generate.grid(1_000_000), grid)
        quads = os.path.join(folder, "quads.obj")
        bench_load.write_obj_quads(quads, np.random.default_rng(0))
        for name, path in (("wavy grid, tagged", grid), ("quad grid OBJ, Blender style", quads)):
            try:
                out = subprocess.run([sys.executable, os.path.abspath(__file__), "--file", path],
                                     capture_output=True, text=True, timeout=TIMEOUT_S,
                                     check=True).stdout
            except subprocess.TimeoutExpired:
                print(f"| {name} | | | skipped: over {TIMEOUT_S} s | | | |", flush=True)
                continue
            r = json.loads(out.strip().splitlines()[-1])
            print(f"| {name} | {r['edges']:,} | {r['faces']:,} | {r['open_s']:.2f} s | "
                  f"{r['click_ms']:.0f} ms | {r['hover_ms']:.1f} ms ({r['first_hover_ms']:.0f}) "
                  f"| {r['rss_mb']:.0f} MB |", flush=True)


def play_cell(kind: str, edges: int) -> dict:
    """In the cell's own process: Play's frames, each a tick (the render and the canvas
    update) then the repaint, of the full picture and of the fast look (View > Fast
    look while moving), in turns of 4 frames, 20 of each; medians of each part."""
    import resource
    import time

    import numpy as np

    app, w = _fitted_window(kind, edges)
    # playing, as far as the window can tell; the bench ticks by hand
    w.player.toggle()
    w.player._timer.setInterval(1 << 30)
    ticks, paints = {True: [], False: []}, {True: [], False: []}
    cpu: dict = {True: [], False: []}
    for turn in range(10):
        fast = turn % 2 == 0
        w.controller.set_option("fast_look", fast)
        w.paper.layer.set_fast(False)
        for _ in range(4):
            c, t = time.process_time(), time.perf_counter()
            w._tick()
            t1 = time.perf_counter()
            w.paper.viewport().repaint()
            ticks[fast].append(t1 - t)
            paints[fast].append(time.perf_counter() - t1)
            cpu[fast].append(time.process_time() - c)
        assert w.paper.layer.fast == fast
    w.player.stop()

    def ms(xs):
        return 1e3 * float(np.median(xs))
    return {"edges": len(w.controller.shown.edges),
            "tick_ms": ms(ticks[False] + ticks[True]),
            "full_paint_ms": ms(paints[False]), "fast_paint_ms": ms(paints[True]),
            "full_ms": ms(np.add(ticks[False], paints[False])),
            "fast_ms": ms(np.add(ticks[True], paints[True])),
            "full_cpu_ms": ms(cpu[False]), "fast_cpu_ms": ms(cpu[True]),
            "rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}


def play_table(sizes) -> None:
    """The speed/quality trade while playing, a row per scene and size."""
    print("\n## Play: the full picture against the fast look while moving (medians of 20 "
          "frames each, taken in turns in one process; a frame is the tick, the same "
          "either way, and the paint)\n")
    print("| scene | edges | tick | paint: full | paint: fast | full / fast paint "
          "| frame: full | frame: fast | frames a second (full → fast) "
          "| CPU a frame (full → fast) | frames a second by CPU | peak RSS |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for kind in ("grid", "bowl"):
        for n in sizes:
            cmd = [sys.executable, os.path.abspath(__file__), "--play", kind, str(n)]
            try:
                out = subprocess.run(cmd, capture_output=True, text=True, timeout=TIMEOUT_S,
                                     check=True).stdout
                r = json.loads(out.strip().splitlines()[-1])
            except subprocess.TimeoutExpired:
                print(f"| {kind} | {n:,} | skipped: over {TIMEOUT_S} s | | | | | | | | | |",
                      flush=True)
                continue
            except subprocess.CalledProcessError as e:
                print(f"| {kind} | {n:,} | failed: {e.stderr.strip()[-80:]} | | | | | | | | | |",
                      flush=True)
                continue
            print(f"| {kind} | {r['edges']:,} | {r['tick_ms']:.0f} ms | "
                  f"{r['full_paint_ms']:.0f} ms | {r['fast_paint_ms']:.0f} ms | "
                  f"{r['full_paint_ms'] / r['fast_paint_ms']:.1f}x | {r['full_ms']:.0f} ms | "
                  f"{r['fast_ms']:.0f} ms | {1e3 / r['full_ms']:.0f} → {1e3 / r['fast_ms']:.0f} "
                  f"| {r['full_cpu_ms']:.0f} → {r['fast_cpu_ms']:.0f} ms "
                  f"| {1e3 / r['full_cpu_ms']:.0f} → {1e3 / r['fast_cpu_ms']:.0f} "
                  f"| {r['rss_mb']:.0f} MB |", flush=True)


def halo_cell(kind: str, edges: int, looks: tuple[str, ...] = ("plain", "halo")) -> dict:
    """In the cell's own process: rotate clicks and repaints with View > Haloed lines
    off and on, in turns (one click of each, 6 turns), on the same scene; medians, in
    wall-clock seconds and in the process's CPU seconds (every thread's: the render and
    the halo plan run on the worker), and the peak RSS of the whole sequence.  A look
    "whole" is haloed with nothing left out (app.layers.BURY_FROM past the scene's
    size: `--halo-whole`, what the buried segments save)."""
    import resource
    import time

    import numpy as np

    app, w = _fitted_window(kind, edges)
    # the cell's ROOT's app, put first on sys.path by _fitted_window
    from app import layers
    bury_from = layers.BURY_FROM
    out: dict = {look: {"click": [], "click_cpu": [], "paint": [], "paint_cpu": []}
                 for look in looks}
    for turn in range(6 * len(looks)):
        look = looks[turn % len(looks)]
        haloed = look != "plain"
        layers.BURY_FROM = 1 << 62 if look == "whole" else bury_from
        w.controller.set_option("halo", haloed)     # the plan for this picture: untimed
        w.paper.viewport().repaint()
        row = out[look]
        c = time.process_time()
        row["click"].append(timed_click(w))
        row["click_cpu"].append(time.process_time() - c)
        c, t = time.process_time(), time.perf_counter()
        w.paper.viewport().repaint()            # the unchanged drawing painted again
        row["paint"].append(time.perf_counter() - t)
        row["paint_cpu"].append(time.process_time() - c)
    res = {"edges": len(w.controller.shown.edges),
           "rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}
    for look, row in out.items():
        for key, xs in row.items():
            res[f"{look}_{key}_ms"] = 1e3 * float(np.median(xs))
    return res


def halo_table(sizes) -> None:
    """Haloed lines against the plain picture, a row per scene and size (issue 27's
    targets: a click within 3x the plain one, a repaint within 2x)."""
    print("\n## Haloed lines against the plain picture (medians of 6 clicks and repaints "
          "each, in turns in one process; wall clock, and CPU seconds of every thread)\n")
    print("| scene | edges | click: plain | click: haloed | haloed / plain "
          "| CPU: plain → haloed (ratio) | repaint: plain | repaint: haloed "
          "| CPU: plain → haloed | peak RSS |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for kind in ("grid", "bowl"):
        for n in sizes:
            cmd = [sys.executable, os.path.abspath(__file__), "--halo", kind, str(n)]
            try:
                out = subprocess.run(cmd, capture_output=True, text=True,
                                     timeout=4 * TIMEOUT_S, check=True).stdout
                r = json.loads(out.strip().splitlines()[-1])
            except subprocess.TimeoutExpired:
                print(f"| {kind} | {n:,} | skipped: over {4 * TIMEOUT_S} s | | | | | | | |",
                      flush=True)
                continue
            except subprocess.CalledProcessError as e:
                print(f"| {kind} | {n:,} | failed: {e.stderr.strip()[-80:]} | | | | | | | |",
                      flush=True)
                continue
            print(f"| {kind} | {r['edges']:,} | {r['plain_click_ms']:.0f} ms "
                  f"| {r['halo_click_ms']:.0f} ms "
                  f"| {r['halo_click_ms'] / r['plain_click_ms']:.1f}x "
                  f"| {r['plain_click_cpu_ms']:.0f} → {r['halo_click_cpu_ms']:.0f} ms "
                  f"({r['halo_click_cpu_ms'] / r['plain_click_cpu_ms']:.1f}x) "
                  f"| {r['plain_paint_ms']:.1f} ms | {r['halo_paint_ms']:.1f} ms "
                  f"| {r['plain_paint_cpu_ms']:.1f} → {r['halo_paint_cpu_ms']:.1f} ms "
                  f"| {r['rss_mb']:.0f} MB |", flush=True)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="1000,10000,100000,1000000")
    ap.add_argument("--cell", nargs=3, metavar=("KIND", "EDGES", "LAYER"), help=argparse.SUPPRESS)
    ap.add_argument("--file", help=argparse.SUPPRESS)
    ap.add_argument("--play", nargs=2, metavar=("KIND", "EDGES"), help=argparse.SUPPRESS)
    ap.add_argument("--room-cell", nargs=3, metavar=("KIND", "EDGES", "LAYER"),
                    help=argparse.SUPPRESS)
    ap.add_argument("--halo", nargs=2, metavar=("KIND", "EDGES"), help=argparse.SUPPRESS)
    ap.add_argument("--halo-whole", nargs=2, metavar=("KIND", "EDGES"),
                    help="one haloed-lines cell with a third look in the turns: haloed, "
                    "nothing left out (prints JSON)")
    ap.add_argument("--only", choices=("play", "halo", "room"), help="run only this table")
    args = ap.parse_args()
    if args.play:
        print(json.dumps(play_cell(args.play[0], int(args.play[1]))))
        return 0
    if args.room_cell:
        kind, edges, layer = args.room_cell
        print(json.dumps(room_cell(kind, int(edges), layer)))
        return 0
    if args.halo:
        print(json.dumps(halo_cell(args.halo[0], int(args.halo[1]))))
        return 0
    if args.halo_whole:
        print(json.dumps(halo_cell(args.halo_whole[0], int(args.halo_whole[1]),
                                   ("plain", "halo", "whole"))))
        return 0
    if args.file:
        print(json.dumps(file_cell(args.file)))
        return 0
    if args.cell:
        kind, edges, layer = args.cell
        print(json.dumps(cell(kind, int(edges), layer)))
        return 0
    sizes = [int(s) for s in args.sizes.split(",")]
    if args.only == "play":
        play_table(sizes)
        return 0
    if args.only == "room":
        room_table(sizes)
        return 0
    if args.only == "halo":
        halo_table(sizes)
        return 0
    print("## The window, offscreen, 1200 x 900 at Fit (medians; each cell its own process)\n")
    print("| scene | canvas | edges | open + first paint | rotate click | floor | click / floor "
          "| hover (first) | repaint | peak RSS |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for kind in ("grid", "bowl"):
        for n in sizes:
            for layer in ("new", "halo", "room", "old"):
                cmd = [sys.executable, os.path.abspath(__file__), "--cell", kind, str(n), layer]
                try:
                    out = subprocess.run(cmd, capture_output=True, text=True,
                                         timeout=TIMEOUT_S, check=True).stdout
                    r = json.loads(out.strip().splitlines()[-1])
                except subprocess.TimeoutExpired:
                    print(f"| {kind} | {layer} | {n:,} | skipped: over {TIMEOUT_S} s | | | | | | |",
                          flush=True)
                    continue
                except subprocess.CalledProcessError as e:
                    print(f"| {kind} | {layer} | {n:,} | failed: {e.stderr.strip()[-80:]} "
                          "| | | | | | |", flush=True)
                    continue
                print(f"| {kind} | {layer} | {r['edges']:,} | {r['open_s']:.2f} s | "
                      f"{r['click_ms']:.0f} ms | {r['floor_ms']:.0f} ms | "
                      f"{r['click_ms'] / r['floor_ms']:.1f}x | {r['hover_ms']:.1f} ms "
                      f"({r['first_hover_ms']:.0f}) | {r['repaint_ms']:.0f} ms | "
                      f"{r['rss_mb']:.0f} MB |", flush=True)
    halo_table(sizes)
    play_table(sizes)
    room_table(sizes)
    if 1_000_000 in sizes:
        files_table()
    return 0


if __name__ == "__main__":
    sys.exit(main())
