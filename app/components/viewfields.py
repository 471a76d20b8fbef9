"""The Window and planes settings as text, read by one set of rules (no Qt): the
fields of View ▸ Window and planes… and the command line's --window, --near, --far
and --scale.  Each text is a plain decimal (dc.parse_decimal, as in model files);
far may be empty or "none" for no far plane; the core's dc.View then checks the
values together (xmax > xmin, a square window, 0 < near < far, scale > 0) and its
refusal is the message.
"""

from __future__ import annotations

from typing import Any

import durer_core as dc

#: dc.View's fields, in the dialog's order.
FIELDS = ("xmin", "xmax", "ymin", "ymax", "near", "far", "scale")
#: What --window gives, in its order.
WINDOW = FIELDS[:4]
#: The texts that mean "no far plane" (the dialog's empty field says "none").
NO_FAR = ("", "none")


def parse_number(key: str, text: str) -> float:
    """The value typed for `key`, a plain decimal as in model files (dc.parse_decimal:
    not "1_000", "inf" or "nan"); ValueError with a message for people otherwise."""
    try:
        return dc.parse_decimal(text)
    except ValueError:
        hint = " (write 1000, not 1_000 or 1,000)" if any(c in text for c in "_,") else ""
        raise ValueError(f"{key} must be a number, got {text!r}{hint}") from None


def parse_field(key: str, text: str) -> float | None:
    """One field's text as dc.View takes it: a number, or None for far given as
    empty or "none"; ValueError for an empty field that needs a number."""
    text = text.strip()
    if key == "far" and text.lower() in NO_FAR:
        return None
    if not text:
        raise ValueError(f"{key} must be a number, got nothing")
    return parse_number(key, text)


def parse_window(text: str) -> dict:
    """--window's "XMIN,XMAX,YMIN,YMAX" as {"xmin": ..., "ymax": ...}: four numbers,
    comma-separated (their order and squareness are dc.View's to check)."""
    parts = text.split(",")
    if len(parts) != len(WINDOW):
        raise ValueError("the window is four numbers XMIN,XMAX,YMIN,YMAX, comma-separated "
                         f"(the default is -0.5,0.5,-0.5,0.5), got {len(parts)} "
                         f"{'value' if len(parts) == 1 else 'values'}")
    return {key: parse_field(key, part) for key, part in zip(WINDOW, parts, strict=True)}


def view_with(base: dc.View, values: dict) -> dc.View:
    """`base` with the fields in `values` ({field: value}) changed; ValueError with
    the core's message when the result is not a view."""
    return dc.View(**{**base.as_dict(), **values})


def view_of_texts(texts: dict) -> dc.View:
    """The view that every field's text ({field: text}, all of FIELDS) names;
    ValueError with a message for people (the first field that is not a number, or
    the core's refusal)."""
    # Any: far may be None and the others are floats, which no one value type says
    fields: dict[str, Any] = {key: parse_field(key, texts[key]) for key in FIELDS}
    return dc.View(**fields)
