"""durer_core: the pure core of the Duerer test bed (numpy only, never Qt).

    import durer_core as dc
    d = dc.render(dc.cube(), dc.View())

Everything the app uses is named here; app/ never imports a submodule (a test checks).
"""

from .checkrenderer import CaseResult, CheckReport, check_renderer, describe_exception
from .compare import (
                    ERROR_LEVELS,
                    ERROR_RANGE,
                    DrawingComparison,
                    compare_drawings,
                    error_levels,
                    read_segments,
                    sample_edges,
                    segment_distance,
)
from .drawing import Drawing, composite
from .faces import feature_edge_indices, feature_edges
from .files import (
                    MODEL_SUFFIXES,
                    SAVE_SUFFIXES,
                    FileNote,
                    ModelFormatError,
                    load_model,
                    load_model_with_notes,
                    parse_decimal,
                    replacing,
                    save_model,
)
from .halo import Halo
from .lookat import look_at
from .model import MAX_COORDINATE, PLANES, Model, concatenate, cube, plane_rotation, scene_center
from .moving import MarkCount, mark_count, move_step
from .observer import Observer, RoomDrawing, render_room, render_strings
from .placement import frame_model, frame_offset, needs_framing
from .progress import Cancelled
from .render import PRECISIONS, STRATEGIES, render
from .room import ROOM_PARTS, Room, default_strings, room, strings_for
from .rotation import Rotation
from .squares import (
                    DEFAULT_LIGHT,
                    NO_FACES_MESSAGE,
                    Squares,
                    lamp_direction,
                    render_squares,
                    square_ray,
)
from .trade import Comparison, Trade, TradeRow, compare_with_exact, measure_trade
from .validate import MAX_SQUARES, validate_feature_angle, validate_light, validate_square_count
from .view import View, picture_to_plane
from .visibility import VisibleLines, visible_lines


def _version() -> str:
    """The installed distribution's version (pyproject.toml's), as Help ▸ About reads it;
    "0+unknown" in a tree that was never installed."""
    from importlib.metadata import PackageNotFoundError, version
    try:
        return version("durer")
    except PackageNotFoundError:
        return "0+unknown"


#: The version of the installed `durer` distribution, e.g. "0.1.0".
__version__ = _version()

__all__ = ["Cancelled", "Drawing", "Halo", "FileNote", "MAX_COORDINATE",
           "MODEL_SUFFIXES", "Model", "PLANES", "PRECISIONS",
           "Rotation", "SAVE_SUFFIXES", "STRATEGIES", "View", "composite", "concatenate", "cube",
           "feature_edge_indices", "feature_edges", "frame_model",
           "frame_offset", "needs_framing", "parse_decimal", "plane_rotation", "render", "scene_center",
           "ModelFormatError", "load_model", "load_model_with_notes", "replacing", "save_model",
           "look_at", "picture_to_plane", "ROOM_PARTS", "Room", "room", "default_strings",
           "strings_for", "Observer", "RoomDrawing", "render_room", "render_strings",
           "MarkCount", "mark_count", "move_step",
           "MAX_SQUARES", "NO_FACES_MESSAGE", "Squares", "render_squares", "square_ray", "lamp_direction",
           "DEFAULT_LIGHT", "validate_feature_angle", "validate_light", "validate_square_count",
           "CheckReport", "CaseResult", "check_renderer", "describe_exception",
           "VisibleLines", "visible_lines",
           "Comparison", "Trade", "TradeRow", "compare_with_exact", "measure_trade",
           "ERROR_LEVELS", "ERROR_RANGE", "DrawingComparison", "compare_drawings",
           "error_levels", "read_segments", "sample_edges", "segment_distance"]
