"""durer_core: the pure core of the Duerer test bed (numpy only, never Qt).

    import durer_core as dc
    d = dc.render(dc.cube(), dc.View())

Everything the app uses is named here; app/ never imports a submodule (a test checks).
"""

from .drawing import Drawing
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
from .model import MAX_COORDINATE, PLANES, Model, cube, plane_rotation
from .placement import frame_model, frame_offset, needs_framing
from .progress import Cancelled
from .render import PRECISIONS, STRATEGIES, render
from .rotation import Rotation
from .squares import MAX_SQUARES, NO_FACES_MESSAGE, Squares, render_squares
from .view import View

__all__ = ["Cancelled", "Drawing", "FileNote", "MAX_COORDINATE",
           "MODEL_SUFFIXES", "Model", "PLANES", "PRECISIONS",
           "Rotation", "SAVE_SUFFIXES", "STRATEGIES", "View", "cube",
           "feature_edge_indices", "feature_edges", "frame_model",
           "frame_offset", "needs_framing", "parse_decimal", "plane_rotation", "render",
           "ModelFormatError", "load_model", "load_model_with_notes", "replacing", "save_model",
           "MAX_SQUARES", "NO_FACES_MESSAGE", "Squares", "render_squares"]
