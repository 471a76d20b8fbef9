"""File > Models: the models shipped in models/, each named as the menu shows it."""

from __future__ import annotations

import os

import durer_core as dc

#: The shelf beside the app: <repository>/models.
# models/ at the top of the tree: app/components/shelf.py is three levels down
FOLDER = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                      "models")


def shelf(folder: str = FOLDER) -> list[tuple[str, str]]:
    """(label, path) for every file in `folder` with a model suffix, sorted by label:
    the model's name, or the file's stem for a file with none (or one that does not
    load; opening it then says why, as for any file), with the file's name after it
    when two files have the same."""
    try:
        names = os.listdir(folder)
    except OSError:
        return []
    out = []
    for n in names:
        path = os.path.join(folder, n)
        if os.path.splitext(n)[1].lower() not in dc.MODEL_SUFFIXES or not os.path.isfile(path):
            continue
        try:
            label = dc.load_model(path).name
        except (OSError, ValueError):
            label = ""
        out.append((label or os.path.splitext(n)[0], path))
    # two files of one name (the candlestick, and the one standing in front of the
    # lute) are told apart by their files
    seen: dict[str, int] = {}
    for label, _ in out:
        seen[label] = seen.get(label, 0) + 1
    out = [(f"{label} ({os.path.basename(path)})" if seen[label] > 1 else label, path)
           for label, path in out]
    return sorted(out, key=lambda e: (e[0].casefold(), e[1]))
