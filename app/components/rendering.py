"""What a render computes from a ViewState and the user's Choices, and the caches
that let the next render skip what did not change (no Qt).

    render(state, choices, caches, progress) -> Rendered

Each model is rendered apart and the drawings composited (dc.composite); a model whose
key (pose, view, precision, strategy, culling, feature edges) did not change keeps its drawing.
The caches are a frozen value the controller owns: a render returns new ones holding
only what it used, so whatever an input no longer needs is dropped with it, and a
refused render leaves the controller's as they were.  Nothing here does geometry of
its own; it only composes core calls.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from typing import cast

import numpy as np

import durer_core as dc

from .options import Choices
from .viewstate import Entry, ViewState


class PoseError(ValueError):
    """A pose the core refuses: a turned or moved model would pass the coordinate
    limit (the command line says "cannot rotate it that far")."""


@dataclass(frozen=True)
class Caches:
    """drawn    : per model of the last render, (key, loaded model, dc.Drawing)
    features : per model, (loaded model, feature angle, kept edge indices): found once
               for the loaded shape, not again on every rotate click
    squares  : (key, dc.Squares, loaded models) of the last graph-paper render, or ()
    halo     : (dc.Drawing, dc.Halo) for the last haloed picture, or ()
    observer : (loaded models, view, dc.Observer) of the room: the observer stays
               where the user put it while the same models are shown in the same view
    composite: (the models' drawings, their dc.composite): the same drawings give the
               same picture, so its halo plan is kept too (a toggle of the room)
    lines    : (the composite, its key, HiddenLines) of the last picture with hidden
               lines dashed or removed: Dashed to Removed and back cuts nothing again
    """
    drawn: tuple = ()
    features: tuple = ()
    squares: tuple = ()
    halo: tuple = ()
    observer: tuple = ()
    composite: tuple = ()
    lines: tuple = ()


#: The room is a small view: past this many edges in the scene it draws a reduced
#: copy of each model and of the picture on the frame (issue 23) ...
ROOM_EDGES = 50_000
#: ... of this many of the scene's edges (never more than ROOM_EDGES).  A third of the
#: room view's 600 px holds the models: 15,000 edges show the 1e6-edge grid's waves
#: and the bowl's outline as 50,000 did (snapshots compared), while a rotate click pays
#: for a room of 3.3 times fewer edges (issue 23: at most 1.5 times the plain click at
#: 1e6; in one process, in turns, on the loaded machine, the grid's was 1.28-1.58
#: times with 20,000 and 1.18-1.31 times with 15,000; the bowl's 1.1 either way).
#: Their dots (about 58,000 of the grid's, models and marks) stay past the
#: 50,000 beyond which the light look leaves dots out, while all of the picture is in
#: view; at 10,000 the room's dots would be drawn, a blob.
ROOM_KEPT = 15_000


def room_budget() -> int:
    """The edges a reduced room keeps: ROOM_KEPT, at most ROOM_EDGES."""
    return min(ROOM_KEPT, ROOM_EDGES)


#: What a render asks of the core, counted in edges of a plain float64 render (one
#: edge: 1).  Each costly row adds its own, per edge it works on: measured against the
#: plain render in one process at 1e4 and 1e5 edges (the wavy grid and the bowl of
#: spaghetti, 2 cores, loaded; docs/incoming/room.md), rounded up.
HALO_WORK = 10          # dc.Halo: the depths, the sort, the shared ends (6x to 16x)
HIDDEN_WORK = 20        # dc.visible_lines (10x to 20x)
ROOM_WORK = 25          # per edge the room draws: dc.room, its hull, dc.render_room
#: The graph-paper method's rays, per face (past controller.SLOW_FACES faces a
#: render went to the worker before the work was counted: the same line).
SQUARES_WORK = 2


def work(state: ViewState, choices: Choices) -> float:
    """How much a render of `state` with `choices` asks, in edges of a plain render:
    the edges, plus each costly row's share (halos, hidden lines, the room of at most
    ROOM_EDGES edges, the graph-paper method's faces); inf in exact precision (a
    Fraction per coordinate).  The controller sends a render past its SLOW_EDGES to
    the worker, whatever made it big.

    Returns
    -------
    float
        The work, >= the scene's edge count.
    """
    if choices.precision == "exact":
        return float("inf")
    edges = state.edge_count()
    total = float(edges)
    if choices.halo:
        total += HALO_WORK * edges
    if choices.hidden_lines != "shown":
        total += HIDDEN_WORK * edges
    if choices.room:
        # the room draws the models and the picture on its frame: twice the edges it keeps
        total += ROOM_WORK * 2 * min(edges, ROOM_EDGES)
    if choices.squares:
        total += SQUARES_WORK * state.face_count()
    return total


@dataclass(frozen=True, eq=False)
class Reduction:
    """What a reduced room kept, to name true items: per model, the true vertex of
    each kept vertex and the true edge of each kept edge ((n,) and (m,) int64), and
    the true picture rows of the kept dots and segments."""
    vertices: tuple
    edges: tuple
    dot_rows: np.ndarray
    segment_rows: np.ndarray
    kept: int
    total: int

    @property
    def note(self) -> str:
        return f"room: {self.kept:,} of {self.total:,} edges"


@dataclass(frozen=True, eq=False)
class RoomPicture:
    """View > Show the room's pictures, made with the render: room (dc.Room of the
    picture and the displayed models, or of a reduced copy of both past ROOM_EDGES),
    observer (dc.Observer), drawing (dc.RoomDrawing, the room as the observer sees it,
    its sources naming true vertices, edges and picture rows), reduction (a Reduction,
    None when nothing was left out), cull (the render culled back faces)."""
    room: dc.Room
    observer: dc.Observer
    drawing: dc.RoomDrawing
    reduction: Reduction | None = None
    cull: bool = False

    @property
    def note(self) -> str:
        return "" if self.reduction is None else self.reduction.note

    def render(self, observer: dc.Observer) -> dc.RoomDrawing:
        """The room from another observer (a drag, the wheel), sources named truly."""
        return true_sources(dc.render_room(self.room, observer,
                                           cull_back_faces=self.cull), self.reduction)


@dataclass(frozen=True, eq=False)
class HiddenLines:
    """View ▸ Hidden lines dashed or removed: mode ("dashed" | "removed"), visible
    (the dc.Drawing of the visible pieces and dots: the picture), hidden (that of the
    hidden ones), and per hidden piece the model and face hiding it ((M_hidden,)
    int64, dc.VisibleLines.hidden_model and hidden_face).  Both Drawings name their
    pieces' models by their own segment_sources and their edges as the displayed
    models' edges (feature edges renumbered as render's are)."""
    mode: str
    visible: dc.Drawing
    hidden: dc.Drawing
    hidden_model: np.ndarray
    hidden_face: np.ndarray


@dataclass(frozen=True)
class Rendered:
    """drawing : the composited dc.Drawing;  shown : the displayed dc.Models;
    render_s : seconds (the room's pictures included);  squares : dc.Squares or None;
    halo : dc.Halo or None;  room : a RoomPicture or None;  caches : what the next
    render may reuse;  hidden : a HiddenLines with hidden lines dashed or removed
    (drawing is then its visible pieces), else None."""
    drawing: dc.Drawing
    shown: tuple
    render_s: float
    squares: dc.Squares | None
    halo: dc.Halo | None
    caches: Caches
    room: RoomPicture | None = None
    hidden: HiddenLines | None = None


def render(state: ViewState, choices, caches: Caches = Caches(), progress=None,
           release=None) -> Rendered:
    """Draw `state` with `choices` (app/components/options.py).  Raises the core's ValueError
    (PoseError for a pose past the coordinate limit), and dc.Cancelled when
    progress(done, total) returns False.  release(): called before a new halo plan
    is made, when the old one (in `caches`) cannot serve: the caller drops its own
    references to it, so that at 1e6 edges the two plans are not held at once."""
    t0 = time.perf_counter()
    entries = state.entries()
    center = state.center()
    old = {key: (model, d) for key, model, d in caches.drawn}
    features = _features_of(caches.features, entries)
    shown, parts, drawn = [], [], []
    sizes = [len(e.model.vertices) + len(e.model.edges) for e in entries]
    total, done = sum(sizes), 0
    for entry, size in zip(entries, sizes, strict=True):
        model = _shown(state, entry, center, len(entries))
        key = _key(state, choices, entry, center)
        hit = old.get(key)
        if hit is not None and hit[0] is entry.model:      # not a new one at an old id
            d = hit[1]
        else:
            d, features = _render_one(state.view, choices, entry.model, model, features,
                                      _shifted(progress, done, total))
        shown.append(model)
        parts.append(d)
        drawn.append((key, entry.model, d))
        done += size
    squares = _squares(state, choices, shown, caches.squares, progress) if choices.squares \
        else ()
    was = caches.composite
    same = bool(was) and len(was[0]) == len(parts) and all(
        a is b for a, b in zip(was[0], parts, strict=True))
    d = was[1] if same else dc.composite(parts)
    whole = d
    lines: tuple = ()           # Caches.lines' (whole, key, HiddenLines), or ()
    if choices.hidden_lines != "shown":
        lines = _hidden_lines(state, choices, d, shown, caches.lines, features, progress)
        d = lines[2].visible
    halo: tuple = ()            # Caches.halo's (dc.Drawing, dc.Halo), or ()
    if choices.halo:
        if caches.halo and caches.halo[0] is d:
            halo = caches.halo
        else:
            caches = replace(caches, halo=())
            if release is not None:
                release()
            halo = (d, _halo_plan(d, progress))
    b = d.bounds()          # min and max carry any NaN or inf; the status bar reuses them
    if b is not None and not (np.isfinite(b[0]).all() and np.isfinite(b[1]).all()):
        # the core promises finite output; never let a NaN reach the screen
        raise ValueError("the renderer produced a non-finite coordinate")
    room = None
    observer: tuple = ()        # Caches.observer's (models, view, dc.Observer), or ()
    if choices.room:
        stage = getattr(progress, "stage", None)
        if stage is not None:
            stage(ROOM_STAGE)         # not a dialog sitting at 100 % meanwhile
        room, features = _room(state, choices, d, shown, caches.observer, features)
        observer = (tuple(e.model for e in entries), state.view, room.observer)
    kept = Caches(tuple(drawn), tuple(features), squares, halo, observer,
                  (tuple(parts), whole), lines)
    return Rendered(d, tuple(shown), time.perf_counter() - t0,
                    squares[1] if squares else None, halo[1] if halo else None, kept, room,
                    replace(lines[2], mode=choices.hidden_lines) if lines else None)


def _hidden_lines(state: ViewState, choices, whole: dc.Drawing, shown: list, made: tuple,
                  features: list, progress) -> tuple:
    """(whole, key, HiddenLines): dc.visible_lines of the displayed models, drawing
    the edges the render drew (culled, or only the feature edges, as chosen; every
    face still hides).  The same composite under the same choices keeps its pieces."""
    key = (choices.precision, choices.cull, choices.features,
           choices.feature_angle if choices.features else None)
    if made and made[0] is whole and made[1] == key:
        return made
    drawn, maps = [], []
    for entry, m in zip(state.entries(), shown, strict=True):
        kept = None
        if choices.features:
            kept, features = _feature_edges(features, entry.model, choices.feature_angle)
            m = m.with_edges(m.edges.take(kept, axis=0))
        drawn.append(m)
        maps.append(kept)
    vl = dc.visible_lines(drawn, state.view, precision=choices.precision,
                          progress=progress, cull_back_faces=choices.cull)
    lines = HiddenLines(choices.hidden_lines, _edges_renumbered(vl.visible, maps),
                        _edges_renumbered(vl.hidden, maps), vl.hidden_model, vl.hidden_face)
    return (whole, key, lines)


def _edges_renumbered(d: dc.Drawing, maps: list) -> dc.Drawing:
    """`d` with each piece's edge named as its displayed model's edge: maps[k] the
    displayed edge of each drawn edge of model k (feature edges), or None (the same)."""
    if all(m is None for m in maps):
        return d
    edges = np.array(d.segment_edges)
    for k, m in enumerate(maps):
        if m is not None:
            mine = d.segment_sources == k
            edges[mine] = m.take(edges[mine])
    return replace(d, segment_edges=edges)


def _room(state: ViewState, choices, d: dc.Drawing, shown: list, kept: tuple,
          features: list) -> tuple[RoomPicture, list]:
    """(the room of this picture, features): dc.room and dc.render_room (in float64
    whatever the picture's precision: the room is an illustration, and exact
    arithmetic would make every rotate click wait for it); past ROOM_EDGES, of a
    reduced copy (reduce)."""
    reduction = None
    models_in, d_in = list(shown), d
    if sum(len(m.edges) for m in shown) > ROOM_EDGES:
        models_in, d_in, reduction, features = reduce(state, choices, d, shown, features)
    # a reduced room is new: its picture's segments end at their vertices' marks (a
    # third fewer vertices to turn, clip and draw a click); below ROOM_EDGES the room
    # stays what it was, bit for bit
    room = dc.room(state.view, d_in, models_in, share_ends=reduction is not None)
    models = [e.model for e in state.entries()]
    same = (bool(kept) and kept[1] == state.view and len(kept[0]) == len(models)
            and all(a is b for a, b in zip(kept[0], models, strict=True)))
    observer = kept[2] if same else dc.Observer.default(room)
    rd = true_sources(dc.render_room(room, observer, cull_back_faces=choices.cull), reduction)
    return RoomPicture(room, observer, rd, reduction, choices.cull), features


def _spread(n: int, k: int) -> np.ndarray:
    """(min(n, k),) ascending distinct indices spread evenly over range(n)."""
    if k >= n:
        return np.arange(n, dtype=np.int64)
    return (np.arange(k, dtype=np.int64) * n) // k


def reduce(state: ViewState, choices: Choices, d: dc.Drawing, shown: list,
           features: list) -> tuple[list, dc.Drawing, Reduction, list]:
    """(models, drawing, Reduction, features): about room_budget() of the scene's edges,
    shared among the models by their sizes, each model's feature edges first (at the
    feature angle in use) and then an even spread of the others, with the vertices
    they use and the picture's dots and segments of those; the room draws them without
    faces.  Picture rows keep their order, so the drawing stays one.  What depends
    only on a loaded model (the choice, its renumbered edges, where each true vertex
    and edge went) is found once (_selection); a pose only gathers."""
    total = sum(len(m.edges) for m in shown)
    keep = room_budget()
    models, vmaps, emaps = [], [], []
    dot_rows: list[np.ndarray] = []
    seg_rows: list[np.ndarray] = []
    dot_v: list[np.ndarray] = []
    seg_e: list[np.ndarray] = []
    # a composite's rows come model by model: each model's are one slice of them
    blocks = [_blocks(d.dot_sources, len(shown)), _blocks(d.segment_sources, len(shown))]
    for k, (entry, m) in enumerate(zip(state.entries(), shown, strict=True)):
        budget = max(1, keep * len(m.edges) // total)
        sel, features = _selection(features, entry.model, budget, choices.feature_angle)
        models.append(dc.Model(m.vertices.take(sel.used, axis=0), sel.edges, name=m.name))
        vmaps.append(sel.used)
        emaps.append(sel.keep)
        for rows_out, at_out, sources, index, where, kept_items, bounds in (
                (dot_rows, dot_v, d.dot_sources, d.dot_vertices, sel.vertex_at, sel.used,
                 blocks[0]),
                (seg_rows, seg_e, d.segment_sources, d.segment_edges, sel.edge_at, sel.keep,
                 blocks[1])):
            if bounds is not None:
                lo, hi = int(bounds[k]), int(bounds[k + 1])
                rows, at = kept_rows(index[lo:hi], where, kept_items)
                rows_out.append(rows + lo)
            else:
                mine = np.flatnonzero(sources == k)
                rows, at = kept_rows(index.take(mine), where, kept_items)
                rows_out.append(mine.take(rows))
            at_out.append(at)
    dr = np.concatenate(dot_rows)
    sr = np.concatenate(seg_rows)
    reduced = dc.Drawing(d.dots.take(dr, axis=0), np.concatenate(dot_v),
                         d.segments.take(sr, axis=0), np.concatenate(seg_e),
                         d.segment_clipped.take(sr, axis=0), d.scale,
                         # typed Optional for the constructor, set by its __post_init__
                         cast(np.ndarray, d.dot_sources).take(dr),
                         cast(np.ndarray, d.segment_sources).take(sr))
    kept = sum(len(e) for e in emaps)
    return models, reduced, Reduction(tuple(vmaps), tuple(emaps), dr, sr, kept, total), \
        features


def _blocks(sources: np.ndarray | None, n: int) -> np.ndarray | None:
    """(n + 1,) int64: where each model's rows start in a picture's dot_sources or
    segment_sources (M,) when they are sorted (a composite's are: model by model), so
    that model k's rows are the slice [b[k], b[k + 1]); None when they are not."""
    assert sources is not None                # Drawing.__post_init__ fills them
    if n == 1:                                # every row is the one model's
        return np.array([0, len(sources)], np.int64)
    if len(sources) > 1 and not (sources[1:] >= sources[:-1]).all():
        return None
    return np.searchsorted(sources, np.arange(n + 1, dtype=np.int64))


def kept_rows(index: np.ndarray, where: np.ndarray,
              kept: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(rows, at): the rows of `index` (k,) int (a model's dot_vertices or segment_edges
    in a picture) that name one of the `kept` (u,) items (ascending), ascending, and
    the kept item each names, numbered among `kept` (where (n,) int64: each item's
    number, -1 for one left out; where[kept] is arange(u)).  A render's rows come in
    item order: then the kept items are looked up in them (binary search of the
    15,000 kept, not a gather and a test of each of 1e6 rows, whose temporaries are
    new pages of memory each click); otherwise each row is gathered."""
    n = len(index)
    rising = n < 2 or bool((index[1:] > index[:-1]).all())
    if not rising and not (index[1:] >= index[:-1]).all():
        at = where.take(index)
        ok = np.flatnonzero(at >= 0)
        return ok, at.take(ok)
    if rising and n and int(index[0]) == 0 and int(index[-1]) == n - 1:
        # every item from the first to the last in its own row: row i is item i
        cut = int(np.searchsorted(kept, n))
        return kept[:cut].copy(), np.arange(cut, dtype=np.int64)
    lo = np.searchsorted(index, kept, "left")
    count = np.searchsorted(index, kept, "right") - lo
    if count.size == 0 or int(np.max(count)) <= 1:       # each item in one row at most
        found = np.flatnonzero(count)
        return lo.take(found), found
    # an item in several rows (the pieces of a hidden-lines picture): all of them
    starts = np.repeat(lo - (np.cumsum(count) - count), count)
    total = int(count.sum())
    return np.arange(total, dtype=np.int64) + starts, \
        np.repeat(np.arange(len(kept), dtype=np.int64), count)


@dataclass(frozen=True, eq=False)
class Selection:
    """What a loaded model's reduced copy keeps, found once per model, budget and
    feature angle: keep (k,) int64 the kept edges, ascending; used (u,) int64 the
    vertices they use, ascending; edges (k, 2) int64 the kept edges numbered among
    `used`; vertex_at (n,) and edge_at (m,) int64, each true vertex's and edge's index
    among the kept ones, -1 where left out (a pose gathers with them: no search)."""
    keep: np.ndarray
    used: np.ndarray
    edges: np.ndarray
    vertex_at: np.ndarray
    edge_at: np.ndarray


def _selection(features: list, model: dc.Model, budget: int,
               angle: float) -> tuple[Selection, list]:
    """(Selection, features): which of a loaded model's edges its reduced copy keeps;
    found once per model, budget and angle and kept with the feature edges it starts
    from (a rotate click does not choose again)."""
    key = ("room", budget, angle)
    for hit in features:
        if hit[0] is model and hit[1] == key:
            return hit[2], features
    feat, features = _feature_edges(features, model, angle)
    if len(feat) >= budget:
        keep = feat.take(_spread(len(feat), budget))
    else:
        rest = np.setdiff1d(np.arange(len(model.edges), dtype=np.int64), feat,
                            assume_unique=True)
        keep = np.union1d(feat, rest.take(_spread(len(rest), budget - len(feat))))
    keep = keep.astype(np.int64)
    used = np.unique(model.edges.take(keep, axis=0)).astype(np.int64)
    vertex_at = np.full(len(model.vertices), -1, np.int64)
    vertex_at[used] = np.arange(len(used), dtype=np.int64)
    edge_at = np.full(len(model.edges), -1, np.int64)
    edge_at[keep] = np.arange(len(keep), dtype=np.int64)
    edges = vertex_at.take(model.edges.take(keep, axis=0))
    for a in (keep, used, edges, vertex_at, edge_at):
        a.setflags(write=False)
    chosen = Selection(keep, used, edges, vertex_at, edge_at)
    return chosen, features + [(model, key, chosen)]


def true_sources(rd: dc.RoomDrawing, reduction: Reduction | None) -> dc.RoomDrawing:
    """The dc.RoomDrawing `rd` of a reduced room with its sources naming the true
    models' vertices and edges and the true picture's rows (as an unreduced room's
    do); `rd` itself when nothing was reduced."""
    if reduction is None:
        return rd
    parts = dc.ROOM_PARTS
    model, string, picture = (parts.index(p) for p in ("model", "string", "picture"))

    def translate(part, source, source_model, rules):
        out = np.array(source)
        for which, maps in rules:
            sel = part == which
            if maps is None:
                continue
            if isinstance(maps, np.ndarray):       # picture rows
                mine = sel & (source >= 0)
                out[mine] = maps.take(source[mine])
                continue
            for k, m in enumerate(maps):
                mine = sel & (source_model == k) & (source >= 0)
                out[mine] = m.take(source[mine])
        return out

    seg = translate(rd.segment_part, rd.segment_source, rd.segment_source_model,
                    ((model, reduction.edges), (string, reduction.vertices),
                     (picture, reduction.segment_rows)))
    dot = translate(rd.dot_part, rd.dot_source, rd.dot_source_model,
                    ((model, reduction.vertices), (picture, reduction.dot_rows)))
    return replace(rd, segment_source=seg, dot_source=dot)


def _shown(state: ViewState, entry: Entry, center, n_models: int) -> dc.Model:
    try:
        return state.shown(entry.model, center)
    except ValueError as e:
        # of several models, say which one cannot go so far
        who = f"{entry.path or entry.name}: " if n_models > 1 else ""
        raise PoseError(f"{who}{e}") from None


def _key(state: ViewState, choices, entry: Entry, center) -> tuple:
    """What a model's drawing depends on: the same key, the same drawing."""
    # the centre matters only to a turn: adding a model to an unturned scene
    # keeps the others' drawings
    turned = not state.rotation.is_identity()
    return (id(entry.model), state.shift().tobytes(), state.rotation.matrix.tobytes(),
            np.asarray(center).tobytes() if turned and center is not None else None,
            state.view, choices.precision, choices.strategy, choices.cull, choices.features,
            choices.feature_angle if choices.features else None)


def _features_of(cache: tuple, entries) -> list:
    """The feature-edge cache's entries for the scene's own models only: a long
    session must not keep old ones alive."""
    models = [e.model for e in entries]
    return [hit for hit in cache if any(hit[0] is m for m in models)]


def _feature_edges(features: list, model: dc.Model, angle: float):
    """(indices, features): a loaded model's feature edges at `angle`, from the cache
    when it has them."""
    for hit in features:
        if hit[0] is model and hit[1] == angle:
            return hit[2], features
    kept = dc.feature_edge_indices(model, angle)
    return kept, [h for h in features if h[0] is not model] + [(model, angle, kept)]


def _render_one(view: dc.View, choices, loaded: dc.Model, shown: dc.Model, features: list,
                progress):
    """(drawing, features): one model drawn, with only its feature edges when asked."""
    drawn, kept = shown, None
    if choices.features:
        kept, features = _feature_edges(features, loaded, choices.feature_angle)
        drawn = shown.with_edges(shown.edges.take(kept, axis=0))
    d = dc.render(drawn, view, precision=choices.precision, strategy=choices.strategy,
                  progress=progress, cull_back_faces=choices.cull)
    if kept is not None:
        # number the segments as the shown model's edges, for tooltips and Save
        d = replace(d, segment_edges=kept.take(d.segment_edges))
    return d, features


def _squares(state: ViewState, choices, shown: list, made: tuple, progress) -> tuple:
    """Dürer's second method for the displayed models; a pose, view, n and lamp it
    has seen already keep their squares (a Play tick of another option, Show dots,
    does not cast 1e4 rays again)."""
    models = tuple(e.model for e in state.entries())
    key = (tuple(id(m) for m in models), state.shift().tobytes(),
           state.rotation.matrix.tobytes(), state.view, int(choices.squares_n),
           tuple(choices.light))
    if made and made[0] == key and all(a is b for a, b in zip(made[2], models, strict=False)):
        return made
    sq = dc.render_squares(shown, state.view, n=int(choices.squares_n), light=choices.light,
                           progress=progress)
    return (key, sq, models)


#: What the progress dialog says while the room's pictures are made.
ROOM_STAGE = "Making the room…"
#: What the progress dialog says while the halo plan is made.
HALO_STAGE = "Making the halo plan…"


def _halo_plan(d: dc.Drawing, progress):
    """dc.Halo(d), as a stage of its own in a runner's dialog (progress.stage), with
    its own progress when dc.Halo takes one."""
    stage = getattr(progress, "stage", None)
    if stage is None:
        return dc.Halo(d)
    stage(HALO_STAGE)
    if _halo_takes_progress():
        return dc.Halo(d, progress=progress)
    return dc.Halo(d)


def _halo_takes_progress() -> bool:
    import inspect
    try:
        return "progress" in inspect.signature(dc.Halo).parameters
    except (TypeError, ValueError):
        return False


def _shifted(progress, done: int, total: int):
    """progress for one model of several: its (done, of) counted into the scene's."""
    if progress is None:
        return None
    return lambda k, n: progress(done + k, total)

