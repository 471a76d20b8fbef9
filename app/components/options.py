"""The table of display options, and the user's choices as one frozen value (no Qt).

Each row of OPTIONS is a toggle (View ▸ Show dots) or a choice of one value among
several (View ▸ Arithmetic's precision): its key (the controller's `set_option(key,
value)`), its menu text, shortcut and tip, whether it changes the render or only the paint, its
preference key and default, and its command-line flag and help.  The controller, the
menus and toolbar (and their ticks), the preferences, the command line and Help ▸
Keyboard shortcuts all read it.  SETTINGS are the numbers that go with some options
(the feature angle, the number of squares, the lamp): a preference, a flag and the
core's check each.

`Choices` holds a value for every row of both tables: one frozen dataclass with a field
per row (a test checks them against the tables), changed with dataclasses.replace
(`replace(choices, halo=True)`), so Open and Add keep every choice.  See docs/house.md
(The app, from file to pixels) for how to add a row.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any, Callable

import durer_core as dc

#: The View menu's groups, in order; a row says in which one its action goes.
SECTIONS = ("look", "view", "room")

#: View ▸ Arithmetic: the submenu of the precision and the strategy.
ARITHMETIC = "Arith&metic"

#: How the canvas draws (app/layers.py): "auto" picks the book's look for small
#: pictures and a light one (1 px lines, small dots) for big ones.
STYLES = ("auto", "book", "light")

#: View ▸ Hidden lines: every edge whole (the book's picture), or cut by dc.visible_lines
#: into visible pieces and hidden ones, drawn dashed or not at all.
HIDDEN_LINES = ("shown", "dashed", "removed")


@dataclass(frozen=True)
class Option:
    """key      : the controller's name for it (set_option(key, value), Choices.key)
    text        : the menu's text, & before the mnemonic
    tip         : the action's tooltip and status tip
    default     : a toggle's (bool) or a choice's (one of `values`)
    renders     : True when it changes what the core draws (a new render, on the worker
                  for big scenes), False when only the paint changes
    shortcut    : its key (QKeySequence text), or None
    values      : a choice's values, () for a toggle
    names       : a choice's menu texts, one per value (default: the values)
    value_tips  : a choice's tips, one per value, or ()
    flag        : the command-line flag: a toggle's switch ("--halo"; "--hide" for a
                  toggle that is on by default: `--hide KEY`), a choice's option taking
                  one of `values`; None for none
    help        : the flag's --help text
    pref        : the preference key (default: "show_KEY" for a toggle, KEY for a choice)
    section     : where in the View menu (SECTIONS), or None for a row with no menu
                  entry (yet): its flag and its preference only
    submenu     : a choice's submenu, shared by the rows that name the same one (their
                  groups of ticks one after the other, a separator between: View ▸
                  Arithmetic holds precision and strategy); "" for one of its own
                  called by its text
    """
    key: str
    text: str
    tip: str
    default: Any
    renders: bool
    shortcut: str | None = None
    values: tuple = ()
    names: tuple = ()
    value_tips: tuple = ()
    flag: str | None = None
    help: str = ""
    pref: str = ""
    section: str | None = "look"
    submenu: str = ""

    @property
    def is_choice(self) -> bool:
        return bool(self.values)

    @property
    def label(self) -> str:
        """The menu's text as people read it: "Show dots"."""
        return self.text.replace("&", "")

    @property
    def pref_key(self) -> str:
        return self.pref or (self.key if self.is_choice else f"show_{self.key}")

    def menu_names(self) -> tuple:
        return self.names or self.values

    def check(self, value):
        """`value` as Choices holds it (a bool, or one of `values`); ValueError else."""
        if not self.is_choice:
            if not isinstance(value, bool):
                raise ValueError(f"{self.key} is on or off (True or False), got {value!r}")
            return value
        if value not in self.values:
            raise ValueError(f"{self.key} must be one of {', '.join(self.values)}, "
                             f"got {value!r}")
        return value

    def parse(self, text):
        """A value read from the preferences (the INI file gives strings): the value,
        or ValueError when it is not one (`show_dots=maybe`)."""
        if not self.is_choice and isinstance(text, str):
            return parse_bool(text)
        return self.check(text)

    def write(self, value) -> str:
        return ("true" if value else "false") if not self.is_choice else str(value)


def parse_bool(text) -> bool:
    """An on/off preference as the INI file writes it ("true", "false"; "1", "yes",
    "0", "no" too); ValueError for anything else (`show_dots=maybe`)."""
    if isinstance(text, bool):
        return text
    words = {"true": True, "1": True, "yes": True, "false": False, "0": False, "no": False}
    key = text.strip().lower() if isinstance(text, str) else None
    if key not in words:
        raise ValueError(f"on or off (true or false), got {text!r}")
    return words[key]


@dataclass(frozen=True)
class Setting:
    """A number that goes with an option: key (Choices.key), default, the core's
    check (value -> the value as kept, or ValueError), its preference key ("" for
    none), its flag with metavar and help, the toggle its flag turns on, and how a
    text (the INI file's, the flag's) becomes a value (default: check)."""
    key: str
    default: Any
    check: Callable
    pref: str = ""
    flag: str | None = None
    metavar: str = ""
    help: str = ""
    implies: str | None = None
    text: Callable | None = None

    @property
    def pref_key(self) -> str:
        return self.pref

    def parse(self, text):
        """A preference's or a flag's text as the value: ValueError when it is not one."""
        return (self.text or self.check)(text)

    def write(self, value) -> str:
        return repr(value)


def _feature_angle(value) -> float:
    return dc.validate_feature_angle(value)


def _feature_angle_text(text) -> float:
    """The command line's or the INI file's "12.5" (a number, said as one if refused)."""
    try:
        text = float(text)
    except (TypeError, ValueError):
        pass                    # the core says what is wrong with it
    return dc.validate_feature_angle(text)


def _square_count(value) -> int:
    return dc.validate_square_count(value)


def _square_count_text(text) -> int:
    """The INI file's "100"."""
    try:
        value = int(str(text).strip())
    except ValueError:
        value = text
    return dc.validate_square_count(value)


def _light(value) -> tuple:
    return tuple(float(c) for c in dc.validate_light(value))


#: What --light takes, said whenever its text is not that.
LIGHT_FORM = "three numbers X,Y,Z, comma-separated (such as 0.3,0.6,-1)"


def _light_text(text) -> tuple:
    """The command line's "0.3,0.6,-1": three plain decimals (dc.parse_decimal),
    then the core's check (not zero, finite)."""
    parts = [p.strip() for p in str(text).split(",")]
    if len(parts) != 3:
        raise ValueError(f"the lamp's direction is {LIGHT_FORM}, got {len(parts)} "
                         f"{'value' if len(parts) == 1 else 'values'}")
    value = []
    for axis, part in zip("XYZ", parts, strict=True):
        try:
            value.append(dc.parse_decimal(part))
        except ValueError:
            raise ValueError(f"the lamp's direction is {LIGHT_FORM}; its {axis}, "
                             f"{part!r}, is not a number") from None
    return _light(value)


#: Every display toggle and choice.  Adding one is a row here plus what it does
#: (where the render or the paint reads Choices.KEY).
OPTIONS: tuple[Option, ...] = (
    Option("dots", "Show &dots", "Show the projected vertices", True, False, "D",
           flag="--hide"),
    Option("segments", "Show &segments", "Show the projected edges", True, False, "S",
           flag="--hide"),
    Option("cull", "&Cull back faces", "Draw only the faces that face the eye "
           "(Exercise 3.3)", False, True, flag="--cull-back-faces",
           help="draw only the faces that face the eye (Exercise 3.3)"),
    Option("features", "Feat&ure edges only", "Hide the edges between two faces whose "
           "normals are within the feature angle (a triangulation's diagonals)", False, True,
           flag="--feature-edges",
           help="hide the edges between two faces whose normals are within the feature angle"),
    Option("halo", "&Haloed lines", "Draw far to near, each segment with a halo of paper, "
           "so nearer lines hide farther ones (Exercise 3.4)", False, True, "H",
           flag="--halo", help="haloed lines: nearer segments hide the farther ones they "
           "cross (Exercise 3.4)"),
    Option("squares", "&Graph-paper method", "Dürer's second method: a string from the eye "
           "through each square's centre, and the square shaded as bright as what it "
           "touches looks", False, True, "G"),
    # the speed/quality trade made visible (issue 27): while the picture moves (Play, a
    # held Rotate key, a drag in the room) it is drawn without antialiasing in thin
    # pens, and in full once it rests; the picture at rest is the same either way
    Option("fast_look", "Fast &look while moving", "While the picture moves (Play, a held "
           "Rotate key, dragging the room), draw it without antialiasing in thin lines; "
           "the full picture once it rests", True, False, pref="fast_while_moving"),
    Option("style", "Drawing st&yle", "How dots and segments are drawn", "auto", False,
           values=STYLES,
           names=("&Automatic (by size)", "The &book's (round dots, thick lines)",
                  "&Light (1 px lines, every dot)"),
           flag="--style", help="how dots and segments are drawn: the book's look, the "
           "light one of big models, or auto (by size; the default)"),
    # View ▸ Arithmetic: the book's two trades (section 3.3.1 and the precision), one
    # submenu of two groups of ticks
    Option("precision", "&Precision", "The renderer's arithmetic", "float64", True,
           values=tuple(dc.PRECISIONS),
           names=("float&32", "float&64", "e&xact (Fractions; slow)"),
           value_tips=("Render in float32: fast, about 1e-4 mm off at worst on "
                       "ordinary scenes",
                       "Render in float64: within 1e-9 mm of the exact answer",
                       "Render in Fractions, correctly rounded: right to the last bit, "
                       "about 60 µs an edge"),
           flag="--precision", help="the renderer's arithmetic (default float64)",
           section="view", submenu=ARITHMETIC),
    Option("hidden_lines", "Hidde&n lines", "The parts of edges that faces hide "
           "(dc.visible_lines): shown as now, dashed, or removed", "shown", True,
           values=HIDDEN_LINES, names=("&Shown", "&Dashed", "&Removed"),
           value_tips=("Draw every edge whole, hidden or not (the book's picture)",
                       "Draw the hidden parts of edges dashed",
                       "Leave the hidden parts of edges out: what Dürer drew"),
           flag="--hidden-lines", help="the parts of edges that faces hide: shown (the "
           "default), dashed, or removed (exact hidden lines, dc.visible_lines)"),
    # its pictures are made with the render (on the worker for big scenes)
    Option("room", "Sho&w the room", "Beside the picture, the apparatus seen from outside: "
           "the eye, the frame, the models and the strings (Figures 3.3, 3.7(a))", False,
           True, flag="--room", help="with --snapshot: show the room beside the picture "
           "(the apparatus seen from outside, from the default observer)",
           section="room"),
    # the book's trade-off (section 3.3.1): the same numbers either way, at another
    # cost; View ▸ Arithmetic's second group
    Option("strategy", "&Strategy", "How the renderer projects", "vertex", True,
           values=tuple(dc.STRATEGIES),
           names=("Per &vertex (project each vertex once)",
                  "Per &edge (project both ends of every edge)"),
           value_tips=("Project each vertex once and gather per edge (the default)",
                       "Project both ends of every edge (section 3.3.1): the same "
                       "picture to the bit, at another cost"),
           flag="--strategy", help="the renderer's strategy: vertex (project each vertex "
           "once and gather per edge; the default) or edge (both ends of every edge, "
           "section 3.3.1); the same picture to the bit, at another cost",
           section="view", submenu=ARITHMETIC),
    # the trade made visible (issue 29): every dot and segment coloured by how far it
    # is from the exact answer, computed on the worker (app/overlay.py); paint only
    Option("error", "&Error against exact", "Colour every dot and segment by its "
           "distance from the exact answer (1e-16 to 10 mm, a logarithmic scale); past "
           "2,000 edges on a sample", False, False, "E", flag="--error-against-exact",
           help="colour every dot and segment by its distance from the exact answer "
           "(a logarithmic scale, 1e-16 to 10 mm, with a legend); in the window or a "
           "--snapshot", pref="error_against_exact", section="view"),
)

#: View > Graph-paper method's default: 1 mm squares on the book's 100 mm picture.
DEFAULT_SQUARES = 100

SETTINGS: tuple[Setting, ...] = (
    Setting("feature_angle", 1.0, _feature_angle, "feature_angle", "--feature-angle", "DEG",
            "the feature angle: the largest angle in degrees between two faces' normals (0 "
            "flat, 90 a cube's edge, 180 folded back; the planes' angle where the faces are "
            "wound inconsistently) at which their edge is hidden, 0 <= DEG <= 180 (default "
            "1); implies "
            "--feature-edges", implies="features", text=_feature_angle_text),
    Setting("squares_n", DEFAULT_SQUARES, _square_count, "squares_n", "--squares", "N",
            "Dürer's second method: fill N x N squares of the picture, each as bright as "
            "what the string through its centre touches (needs faces); with --snapshot, "
            "--export-json or in the window", implies="squares", text=_square_count_text),
    Setting("light", tuple(dc.DEFAULT_LIGHT), _light, "", "--light", "X,Y,Z",
            "the graph-paper method's lamp: the direction toward it in the eye's "
            "coordinates, three numbers, comma-separated (default 0.3,0.6,-1: above and "
            "behind the eye)", text=_light_text),
)

BY_KEY: dict[str, Option] = {o.key: o for o in OPTIONS}
SETTING_BY_KEY: dict[str, Setting] = {s.key: s for s in SETTINGS}

def _default(key: str) -> Any:
    """The default of the row named `key` (OPTIONS' or SETTINGS')."""
    return (BY_KEY.get(key) or SETTING_BY_KEY[key]).default


@dataclass(frozen=True)
class Choices:
    """What the user chose: one field per row of OPTIONS and SETTINGS, in their order,
    with its default; change it with dataclasses.replace.  Written out so that a type
    checker sees every field; tests/app/test_options.py checks it against the tables
    (a new row needs its field here)."""
    dots: bool = _default("dots")
    segments: bool = _default("segments")
    cull: bool = _default("cull")
    features: bool = _default("features")
    halo: bool = _default("halo")
    squares: bool = _default("squares")
    fast_look: bool = _default("fast_look")
    style: str = _default("style")
    precision: str = _default("precision")
    hidden_lines: str = _default("hidden_lines")
    room: bool = _default("room")
    strategy: str = _default("strategy")
    error: bool = _default("error")
    feature_angle: float = _default("feature_angle")
    squares_n: int = _default("squares_n")
    light: tuple = _default("light")


def choices_of(values: dict) -> Choices:
    """Choices with `values` ({key: value}) checked by their rows; ValueError names
    the first that is not one."""
    checked = {}
    for key, value in values.items():
        row = BY_KEY.get(key) or SETTING_BY_KEY.get(key)
        if row is None:
            raise ValueError(f"there is no option {key!r}")
        checked[key] = row.check(value)
    return Choices(**checked)


def as_dict(choices) -> dict:
    return {f.name: getattr(choices, f.name) for f in fields(choices)}


def keyboard_cell(*keys: str) -> tuple[str, str]:
    """(keys, commands) of Help ▸ Keyboard shortcuts for options: ("D / S",
    "Show dots / Show segments")."""
    rows = [BY_KEY[k] for k in keys]
    return " / ".join(r.shortcut or "" for r in rows), " / ".join(r.label for r in rows)
