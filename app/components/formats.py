"""File names the app reads and writes, in one place and without Qt (the command
line checks --snapshot's suffix before Qt starts)."""

from __future__ import annotations

import durer_core as dc

#: What File > Export and --snapshot write, chosen by the name's suffix.
PICTURE_SUFFIXES = (".png", ".svg", ".pdf")

#: The file dialogs' filters.
MODEL_FILTER = ("Models (" + " ".join("*" + s for s in dc.MODEL_SUFFIXES) + ");;"
                "All files (*)")
#: save_model writes the tagged format only, so the dialog offers only its suffixes.
SAVE_FILTER = "Dürer models (" + " ".join("*" + s for s in dc.SAVE_SUFFIXES) + ")"
EXPORT_FILTER = "PNG image (*.png);;SVG drawing (*.svg);;PDF document (*.pdf)"


def suffix_list(suffixes=PICTURE_SUFFIXES) -> str:
    """".png, .svg or .pdf", for messages."""
    return ", ".join(suffixes[:-1]) + " or " + suffixes[-1]
