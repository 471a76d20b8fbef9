"""durer_core: the pure core of the Duerer test bed (numpy only, never Qt).

    import durer_core as dc
    d = dc.render(dc.cube(), dc.View())
"""

from .drawing import Drawing
from .files import ModelFormatError, load_model, save_model
from .model import MAX_COORDINATE, Model, cube, plane_rotation
from .placement import frame_model, frame_offset, needs_framing
from .render import PRECISIONS, STRATEGIES, render
from .rotation import Rotation
from .view import View

__all__ = ["Drawing", "MAX_COORDINATE", "Model", "PRECISIONS", "Rotation", "STRATEGIES",
           "View", "cube", "frame_model", "frame_offset", "needs_framing", "plane_rotation",
           "render", "ModelFormatError", "load_model", "save_model"]
