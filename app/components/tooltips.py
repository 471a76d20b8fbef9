"""What hovering a dot or a segment says, as plain text (no Qt, so it is easy to test).

    vertex_tooltip(3, (0.5, -0.5, 2.5), (30, 30), depth=2.598)
    -> "vertex 3  (0.5, -0.5, 2.5) → (30.00, 30.00) mm, 2.60 from the eye"
    edge_tooltip(2, (2, 3), ((30, 70), (30, 30)), depths=(2.598, 2.598))
    -> "edge 2: 2–3  (30.00, 70.00) → (30.00, 30.00) mm, 2.60 → 2.60 from the eye"

The depth (Exercise 3.1's distance) is the string's length from the eye, in the
model's units; an unknown one (NaN, or None) is left out.

When the model shown was placed or rotated, its coordinates are not the file's: the
tooltip then adds the file's own, "(file: -0.5, -0.5, -0.5)".

Model coordinates are shown as a person would write them (0.5, not 0.5000000001 or
64.2857142857143); picture coordinates in mm with two decimals (0.01 mm is far finer
than anything on a screen or a page).
"""

from __future__ import annotations

import math

ARROW = "\u2192"     # →
DASH = "\u2013"      # – (en dash between the two vertex ids of an edge)


def format_coord(x: float) -> str:
    """A model coordinate with at most 4 decimals (trailing zeros dropped), or in
    exponent notation when it is very large or very small: 0.5, -2.5, 64.2857, 1e-07."""
    x = float(x)
    if not math.isfinite(x):
        return "?"
    if x == 0.0:
        return "0"       # also for -0.0: a sign on zero only confuses
    if 1e-4 <= abs(x) < 1e7:
        s = f"{x:.4f}".rstrip("0").rstrip(".")
        return "0" if s in ("-0", "") else s
    return f"{x:.4g}"


def format_mm(x: float) -> str:
    """A picture coordinate in mm with two decimals, never "-0.00"."""
    x = float(x)
    if not math.isfinite(x):
        return "?"
    s = f"{x:.2f}"
    return "0.00" if s == "-0.00" else s


def format_point3(p) -> str:
    """(x, y, z) of a model vertex."""
    return "(" + ", ".join(format_coord(c) for c in p) + ")"


def format_point_mm(p) -> str:
    """(X, Y) of a picture point, without the unit."""
    return f"({format_mm(p[0])}, {format_mm(p[1])})"


def format_depth(d) -> str:
    """A distance from the eye: two decimals ("2.60"), as the picture's mm are, or in
    exponent notation when very large or very small; "" when unknown."""
    if d is None or not math.isfinite(float(d)):
        return ""
    d = float(d)
    if d == 0.0 or 0.01 <= d < 1e7:
        return f"{d:.2f}"
    return f"{d:.3g}"


def _known(*depths) -> bool:
    return all(format_depth(d) for d in depths)


def vertex_tooltip(vertex: int, source, mm, file=None, depth=None) -> str:
    """vertex : the vertex's index in the model;  source : (3,) its coordinates in the
    displayed model;  mm : (2,) where its dot is in the picture;  file : optional (3,)
    the same vertex as the file has it, when the model shown was placed or rotated;
    depth : optional, its distance from the eye."""
    text = f"vertex {int(vertex)}  {format_point3(source)} {ARROW} {format_point_mm(mm)} mm"
    if depth is not None and _known(depth):
        text += f", {format_depth(depth)} from the eye"
    if file is not None:
        text += f"  (file: {format_point3(file)[1:-1]})"
    return text


def edge_tooltip(edge: int, ends, mm, clipped=(False, False), sources=None,
                 files=None, depths=None) -> str:
    """edge : the edge's index;  ends : (2,) its vertex indices;  mm : (2, 2) the drawn
    segment, mm[0] toward ends[0];  clipped : (2,) whether clipping moved that end;
    sources : optional (2, 3) displayed coordinates of the two vertices (a second
    line);  files : optional (2, 3) the same vertices as the file has them;
    depths : optional (2,), the drawn ends' distances from the eye."""
    a, b = int(ends[0]), int(ends[1])
    text = (f"edge {int(edge)}: {a}{DASH}{b}  "
            f"{format_point_mm(mm[0])} {ARROW} {format_point_mm(mm[1])} mm")
    if depths is not None and _known(*depths):
        text += f", {format_depth(depths[0])} {ARROW} {format_depth(depths[1])} from the eye"
    c0, c1 = bool(clipped[0]), bool(clipped[1])
    if c0 and c1:
        text += ", clipped at both ends"
    elif c0 or c1:
        text += f", clipped at the end toward vertex {a if c0 else b}"
    if sources is not None:
        text += f"\nfrom {format_point3(sources[0])} to {format_point3(sources[1])}"
    if files is not None:
        text += (f"\n(file: from {format_point3(files[0])} "
                 f"to {format_point3(files[1])})")
    return text


def unmarked_vertex_tooltip(vertex: int, source, file=None) -> str:
    """A vertex that got no mark (outside the view volume, or culled): what the room
    says of it, where it can still be hovered."""
    text = f"vertex {int(vertex)}  {format_point3(source)}: no mark (not in the picture)"
    if file is not None:
        text += f"  (file: {format_point3(file)[1:-1]})"
    return text


def undrawn_edge_tooltip(edge: int, ends, sources) -> str:
    """An edge the picture does not show (wholly outside the view volume, culled or
    not a feature edge), as the room names it."""
    a, b = int(ends[0]), int(ends[1])
    return (f"edge {int(edge)}: {a}{DASH}{b}  not drawn in the picture"
            f"\nfrom {format_point3(sources[0])} to {format_point3(sources[1])}")


def hidden_piece_tooltip(edge: int, ends, mm, params, face: int, model: int,
                         model_name: str = "", depths=None) -> str:
    """A hidden piece of an edge (View ▸ Hidden lines ▸ Dashed): edge : its edge's
    index;  ends : (2,) its vertex indices;  mm : (2, 2) the piece drawn;  params :
    (2,) where its ends lie along the edge (0 at ends[0], 1 at ends[1]);  face, model :
    the face that hides it and the index of that face's model in the scene (named
    `model_name` when given);  depths : optional (2,), its ends' distances from the eye.

    "edge 2: 2–3 hidden from 0.25 to 1 of it  (30.00, 70.00) → (30.00, 30.00) mm,
    hidden behind face 4 of model 0" """
    a, b = int(ends[0]), int(ends[1])
    text = (f"edge {int(edge)}: {a}{DASH}{b}, hidden from {format_coord(params[0])} to "
            f"{format_coord(params[1])} of it  "
            f"{format_point_mm(mm[0])} {ARROW} {format_point_mm(mm[1])} mm")
    if depths is not None and _known(*depths):
        text += f", {format_depth(depths[0])} {ARROW} {format_depth(depths[1])} from the eye"
    who = f" ({model_name})" if model_name else ""
    return text + f"\nhidden behind face {int(face)} of model {int(model)}{who}"
