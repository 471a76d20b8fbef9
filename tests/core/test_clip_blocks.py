"""The clipper works through big scenes in blocks (clip.CHUNK points or edges at a
time, so that its passes run in cache); each point and edge is decided on its own, so
blocks of any size give the very arrays one block gives, to the bit."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import durer_core as dc
from durer_core import clip

from .test_render_properties import scenes, views

props = settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])

FIELDS = ("dots", "dot_vertices", "segments", "segment_edges", "segment_clipped",
          "segment_params", "dot_depths", "segment_depths", "segment_midpoint_depths")


def arrays(model: dc.Model, view: dc.View, precision: str, strategy: str,
           chunk: int) -> dict[str, bytes]:
    """Every array of the drawing, as bytes (so that -0.0 and 0.0 differ), rendered
    with blocks of `chunk`."""
    was = clip.CHUNK
    clip.CHUNK = chunk
    try:
        d = dc.render(model, view, precision=precision, strategy=strategy)
        return {name: np.ascontiguousarray(getattr(d, name)).tobytes() for name in FIELDS}
    finally:
        clip.CHUNK = was


@props
@given(scenes(max_vertices=30), views(), st.sampled_from(["float32", "float64"]),
       st.sampled_from(dc.STRATEGIES), st.integers(1, 7))
def test_blocks_of_any_size_give_the_same_drawing(model, view, precision, strategy, chunk):
    assert clip.CHUNK >= 1000                  # the scenes here fit in one block
    whole = arrays(model, view, precision, strategy, clip.CHUNK)
    assert arrays(model, view, precision, strategy, chunk) == whole


@pytest.mark.parametrize("precision", ["float32", "float64"])
def test_blocks_agree_on_the_benchmarks_straddling_scene(precision):
    """Every edge clipped, a fifth of them from behind the eye through all five planes,
    some ends refined in double-double: blocks that split the refined rows apart."""
    import sys
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "bench"))
    from scenes import random_scene, straddle_scene

    for make in (straddle_scene, random_scene):
        v, e = make(3000)
        model = dc.Model(v, e)
        whole = arrays(model, dc.View(), precision, "vertex", clip.CHUNK)
        for chunk in (1, 97, 1024):
            assert arrays(model, dc.View(), precision, "vertex", chunk) == whole
