"""Whether a model's faces make closed, outward-wound solids (for the shelf's tests)."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass

import numpy as np


@dataclass
class Part:
    faces: list[int]           # indices into model.faces
    unpaired: list[tuple]      # directed edges not matched by exactly one reverse
    volume: float              # signed: positive when the normals point out


def closed_parts(model) -> list[Part]:
    """The model's face-bearing parts (faces joined through shared vertices), each
    with the directed edges that break closure and its signed volume.

    A closed surface wound consistently uses each edge once each way, and by the
    divergence theorem sum over triangles of P0 . (P1 x P2) / 6 is its volume,
    positive exactly when every normal (P1 - P0) x (P2 - P0) points out."""
    parent = list(range(len(model.vertices)))

    def root(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for f in model.faces:
        for v in f[1:]:
            parent[root(int(v))] = root(int(f[0]))
    groups: dict[int, list[int]] = {}
    for i, f in enumerate(model.faces):
        groups.setdefault(root(int(f[0])), []).append(i)
    v = model.vertices
    parts = []
    for faces in groups.values():
        directed, volume = Counter(), 0.0
        for i in faces:
            f = model.faces[i].tolist()
            directed.update(zip(f, f[1:] + f[:1], strict=True))
            for a, b in zip(f[1:-1], f[2:], strict=True):       # a fan of triangles
                volume += float(np.dot(v[f[0]], np.cross(v[a], v[b]))) / 6
        unpaired = [e for e, n in directed.items() if n != 1 or directed[(e[1], e[0])] != 1]
        parts.append(Part(faces, unpaired, volume))
    return parts
