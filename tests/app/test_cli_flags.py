"""Issue 25, item 7: the command line's messages and the settings it was missing —
--window, --near, --far and --scale read by the Window and planes dialog's rules,
--strategy as a row of the table of display options, values that start with a minus
sign, --light's message, and why an output cannot be written."""

import errno
import json
import os
import sys
from pathlib import Path

import pytest
from PySide6.QtWidgets import QMenu

import durer_core as dc
from app import cli
from app import settings as prefs
from app.components import options as opts
from app.components import viewfields
from app.components.controller import Controller
from app.dialogs import ViewDialog
from app.window import MainWindow
from app.wrapping import plain

from .conftest import centred_cube, write_tagged
from .test_cli import check_json, one_line_error, read_json, run_main


def error_of(capsys, *args) -> str:
    """The one line `args` print on stderr, with exit status 2 and nothing on stdout."""
    assert cli.main(list(args)) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    return one_line_error(captured.err)


# -- values that start with a minus sign ---------------------------------------------------
@pytest.mark.parametrize("argv, joined", [
    (["--window", "-1,1,-1,1"], ["--window=-1,1,-1,1"]),
    (["--light", "-0.3,0.6,-1", "--near", "-.5"], ["--light=-0.3,0.6,-1", "--near=-.5"]),
    (["--win", "-1,1,-1,1"], ["--win=-1,1,-1,1"]),            # argparse's abbreviation
    (["--rotate", "-3"], ["--rotate=-3"]),
    (["--halo", "-1"], ["--halo", "-1"]),                     # takes no value
    (["--window", "--halo"], ["--window", "--halo"]),         # an option, not a value
    (["--window", "-x"], ["--window", "-x"]),                 # not a number's start
    (["--", "--window", "-1"], ["--", "--window", "-1"]),     # nothing after --
    (["m.durer", "--far", "-2", "--", "-3"], ["m.durer", "--far=-2", "--", "-3"]),
])
def test_a_value_with_a_minus_sign_is_joined_to_its_option(argv, joined):
    assert cli.join_signed_values(argv, cli.build_parser()) == joined


@pytest.mark.slow
def test_negative_values_need_no_equals_sign(tmp_path):
    args = cli.parse_args(["--window", "-1,1,-1,1", "--light", "-0.3,0.6,-1",
                           "--rotate", "-2", "--win", "-1,1,-1,1"])
    assert args.view == {"xmin": -1.0, "xmax": 1.0, "ymin": -1.0, "ymax": 1.0}
    assert args.light == (-0.3, 0.6, -1.0) and args.rotate == -2
    # the same in a real process, all the way to the drawing
    r = run_main("--window", "-1,1,-1,1", "--light", "-1,0,-1", "--squares", "20",
                 "--export-json", "-")
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    view = dc.View(-1, 1, -1, 1)
    assert doc["view"] == view.as_dict()
    assert [d["mm"] for d in doc["dots"]] == dc.render(dc.cube(), view).dots.tolist()
    lit = dc.render_squares([dc.cube()], view, n=20, light=(-1, 0, -1))
    assert doc["squares"]["grey"] == lit.grey.tolist()
    default_lamp = dc.render_squares([dc.cube()], view, n=20)
    assert lit.grey.tolist() != default_lamp.grey.tolist()    # the lamp was used


# -- --light ---------------------------------------------------------------------------
@pytest.mark.parametrize("text, message", [
    ("a,b", "--light a,b: the lamp's direction is three numbers X,Y,Z, comma-separated "
            "(such as 0.3,0.6,-1), got 2 values"),
    ("1", "--light 1: the lamp's direction is three numbers X,Y,Z, comma-separated "
          "(such as 0.3,0.6,-1), got 1 value"),
    ("1,a,2", "--light 1,a,2: the lamp's direction is three numbers X,Y,Z, "
              "comma-separated (such as 0.3,0.6,-1); its Y, 'a', is not a number"),
    ("1,2,nan", "--light 1,2,nan: the lamp's direction is three numbers X,Y,Z, "
                "comma-separated (such as 0.3,0.6,-1); its Z, 'nan', is not a number"),
    ("0,0,0", "--light 0,0,0: the light must not be (0, 0, 0): it gives no direction"),
])
def test_light_says_what_it_expects(capsys, text, message):
    line = error_of(capsys, "--light", text, "--export-json", "-")
    assert line == f"durer: {message} (see python main.py --help)"
    assert "could not convert" not in line


@pytest.mark.slow
def test_light_a_b_in_a_real_process():
    r = run_main("--light", "a,b", "--export-json", "-")
    assert r.returncode == 2 and r.stdout == ""
    assert "three numbers X,Y,Z, comma-separated" in one_line_error(r.stderr)


# -- --window, --near, --far, --scale ---------------------------------------------------------
def test_the_view_flags_draw_in_that_view(tmp_path):
    view = dc.View(-1, 1, -1, 1, near=0.5, far=2.6, scale=200)
    doc = read_json(tmp_path, "--window=-1,1,-1,1", "--near", "0.5", "--far", "2.6",
                    "--scale", "200")
    expected = dc.render(dc.cube(), view)
    check_json(doc, expected, view)
    # the far plane cut something, and the numbers are not the default's
    assert expected.n_clipped > 0 and len(doc["dots"]) < 8
    assert doc["dots"][0]["mm"] != dc.render(dc.cube()).dots[0].tolist()


def test_each_view_flag_alone_keeps_the_other_fields(tmp_path):
    for args, view in ((["--scale", "50"], dc.View(scale=50)),
                       (["--near", "2.2"], dc.View(near=2.2)),
                       (["--far", "none"], dc.View()),
                       (["--far", ""], dc.View())):
        doc = read_json(tmp_path, *args)
        check_json(doc, dc.render(dc.cube(), view), view)


def test_a_placed_model_stays_where_it_is_when_the_window_changes(tmp_path):
    """As after the dialog: placed for the default window, then drawn in the new one."""
    v, e = centred_cube()
    path = write_tagged(tmp_path / "centred.durer", v, e, name="centred")
    view = dc.View(-0.25, 0.25, -0.25, 0.25)
    doc = read_json(tmp_path, path, "--window", "-0.25,0.25,-0.25,0.25")
    placed = dc.frame_model(dc.load_model(path), dc.View())
    check_json(doc, dc.render(placed, view), view)
    assert dc.frame_model(dc.load_model(path), view).vertices.tolist() != \
        placed.vertices.tolist()                     # placing for the new one differs


#: (arguments, the message after "durer: "): the dialog's rules and the core's refusals
BAD_VIEWS = [
    (["--window", "1,-1,-1,1"], "--window 1,-1,-1,1: xmax (-1.0) must be greater than "
                                "xmin (1.0)"),
    (["--window", "-1,1,1,-1"], "--window -1,1,1,-1: ymax (-1.0) must be greater than "
                                "ymin (1.0)"),
    (["--window", "0,2,0,1"], "--window 0,2,0,1: the window must be square: width 2.0 "
                              "and height 1.0 differ (the picture would be distorted)"),
    (["--window", "-1,1,-1"], "--window -1,1,-1: the window is four numbers "
                              "XMIN,XMAX,YMIN,YMAX, comma-separated (the default is "
                              "-0.5,0.5,-0.5,0.5), got 3 values"),
    (["--window", "a,1,-1,1"], "--window a,1,-1,1: xmin must be a number, got 'a'"),
    (["--window", "-1,1,-1,"], "--window -1,1,-1,: ymax must be a number, got nothing"),
    (["--window", "-1,inf,-1,1"], "--window -1,inf,-1,1: xmax must be a number, got 'inf'"),
    (["--near", "0"], "--near 0: near (0.0) must be greater than 0: the eye is at z = 0"),
    (["--near", "-1e-3"], "--near -1e-3: near (-0.001) must be greater than 0: the eye "
                          "is at z = 0"),
    (["--far", "0.0001"], "--far 0.0001: far (0.0001) must be greater than near (0.001)"),
    (["--near", "5", "--far", "2"], "--near 5 --far 2: far (2.0) must be greater than "
                                    "near (5.0)"),
    (["--scale", "-5"], "--scale -5: scale (-5.0) must be greater than 0"),
    (["--scale", "1_000"], "--scale 1_000: scale must be a number, got '1_000' (write "
                           "1000, not 1_000 or 1,000)"),
    (["--near", ""], "--near : near must be a number, got nothing"),
]


@pytest.mark.parametrize("args, message", BAD_VIEWS)
def test_a_view_the_core_refuses_is_exit_2_with_its_message(capsys, tmp_path, args,
                                                             message):
    out = tmp_path / "d.json"
    line = error_of(capsys, *args, "--export-json", str(out))
    assert line == f"durer: {message} (see python main.py --help)"
    assert not out.exists()


@pytest.mark.slow
def test_a_refused_view_in_a_real_process():
    r = run_main("--window", "-1,1,-2,2", "--export-json", "-")
    assert r.returncode == 2 and r.stdout == ""
    assert "--window -1,1,-2,2: the window must be square" in one_line_error(r.stderr)


#: The dialog's fields for each command-line case that one field can say.
_AS_FIELDS = {"--window": viewfields.WINDOW, "--near": ("near",), "--far": ("far",),
              "--scale": ("scale",)}


def _as_dialog_texts(args) -> dict | None:
    """{field: text} for the dialog that the view flags `args` give, None when a
    field cannot say it (a count of numbers is --window's alone)."""
    texts = {}
    for flag, value in zip(args[::2], args[1::2], strict=True):
        parts = value.split(",") if flag == "--window" else [value]
        if len(parts) != len(_AS_FIELDS[flag]):
            return None
        texts.update(zip(_AS_FIELDS[flag], parts, strict=True))
    return texts


@pytest.mark.parametrize("args, message", [(a, m) for a, m in BAD_VIEWS
                                           if _as_dialog_texts(a) is not None])
def test_the_dialog_says_what_the_command_line_says(qtbot, args, message):
    """One set of rules: the same texts typed into Window and planes… give the same
    message (without the flags' prefix)."""
    dialog = ViewDialog(dc.View())
    qtbot.addWidget(dialog)
    for key, text in _as_dialog_texts(args).items():
        dialog.edits[key].setText(text)
    dialog.show()
    dialog.accept()
    assert dialog.isVisible()
    flags = " ".join(f"{flag} {value}" for flag, value in zip(args[::2], args[1::2],
                                                                strict=True))
    assert plain(dialog.error_label.text()) == message.removeprefix(flags + ": ")


def test_the_dialog_takes_none_for_no_far_plane_as_the_command_line_does(qtbot):
    dialog = ViewDialog(dc.View(far=3.0))
    qtbot.addWidget(dialog)
    dialog.edits["far"].setText(" None ")
    dialog.show()
    dialog.accept()
    assert not dialog.isVisible() and dialog.result_view() == dc.View()


@pytest.mark.slow
def test_the_view_flags_win_in_the_window_too(qtbot):
    w = cli.open_window(cli.parse_args(["--window", "-1,1,-1,1", "--scale", "150"]))
    qtbot.addWidget(w)
    assert w.controller.state.view == dc.View(-1, 1, -1, 1, scale=150)
    assert w.current_drawing().dots.tolist() == \
        dc.render(dc.cube(), dc.View(-1, 1, -1, 1, scale=150)).dots.tolist()


# -- --strategy ---------------------------------------------------------------------------
@pytest.fixture
def strategies(monkeypatch):
    """The strategy of every dc.render call."""
    seen, real = [], dc.render

    def spy(*args, **kwargs):
        seen.append(kwargs.get("strategy", "vertex"))
        return real(*args, **kwargs)
    monkeypatch.setattr(dc, "render", spy)
    return seen


@pytest.mark.parametrize("strategy", dc.STRATEGIES)
def test_strategy_reaches_the_render(tmp_path, strategies, strategy):
    doc = read_json(tmp_path, "--strategy", strategy)
    assert strategies[-1] == strategy             # the render that was written
    check_json(doc, dc.render(dc.cube(), strategy=strategy))
    # the book's claim (section 3.3.1): the same picture either way, to the bit
    check_json(doc, dc.render(dc.cube(), strategy="vertex" if strategy == "edge"
                              else "edge"))


def test_the_controller_renders_again_when_the_strategy_changes(strategies):
    c = Controller()
    assert c.choices.strategy == "vertex" and strategies == ["vertex"]
    before = c.drawing
    assert c.set_option("strategy", "edge")
    assert strategies == ["vertex", "edge"] and c.drawing is not before
    assert c.drawing.dots.tolist() == before.dots.tolist()
    with pytest.raises(ValueError, match="strategy must be one of vertex, edge"):
        c.set_option("strategy", "diagonal")


def test_a_bad_strategy_is_exit_2(capsys):
    line = error_of(capsys, "--strategy", "diagonal")
    assert "--strategy" in line and "'vertex', 'edge'" in line


@pytest.mark.slow
def test_strategy_in_a_real_process():
    edge = run_main("--strategy", "edge", "--export-json", "-")
    vertex = run_main("--export-json", "-")
    assert edge.returncode == vertex.returncode == 0, edge.stderr
    assert edge.stdout == vertex.stdout and json.loads(edge.stdout)["models"] == ["cube"]
    bad = run_main("--strategy", "diagonal", "--export-json", "-")
    assert bad.returncode == 2 and "--strategy" in one_line_error(bad.stderr)


@pytest.mark.slow
def test_strategy_and_precision_are_view_arithmetic(qtbot):
    # issue 29: the strategy, a row with no menu entry before, is View > Arithmetic's
    # second group of ticks, under the precision's
    row = opts.BY_KEY["strategy"]
    assert row.is_choice and row.values == dc.STRATEGIES and row.section == "view"
    assert row.flag == "--strategy" and row.pref_key == "strategy" and row.renders
    w = MainWindow()
    qtbot.addWidget(w)
    # the menus by title, not QAction.menu(): PySide6 6.8's wrapper of it is stale
    menus = {m.title(): m for m in w.findChildren(QMenu)}
    view, sub = menus["&View"], menus["Arith&metic"]
    assert sub.menuAction() in view.actions()
    assert "&Precision" not in [a.text() for a in view.actions()]
    texts = [a.text() for a in sub.actions()]
    assert texts == ["float&32", "float&64", "e&xact (Fractions; slow)", "",
                     "Per &vertex (project each vertex once)",
                     "Per &edge (project both ends of every edge)"]
    assert [a.isChecked() for a in sub.actions() if a.text()] == \
        [False, True, False, True, False]
    w.controls.strategy_actions["edge"].trigger()
    assert w.controller.choices.strategy == "edge"
    assert w.controls.strategy_actions["edge"].isChecked()
    assert not w.controls.strategy_actions["vertex"].isChecked()
    assert w.controls.precision_actions["float64"].isChecked()     # two groups apart
    w.close()
    assert prefs.read_start().choices.strategy == "edge"


@pytest.mark.slow
def test_the_strategy_flag_reads_the_same_row_and_ticks_it(qtbot):
    from app import cli
    args = cli.parse_args(["--strategy", "edge"])
    w = cli.open_window(args)
    qtbot.addWidget(w)
    assert w.controller.choices.strategy == "edge"
    assert w.controls.strategy_actions["edge"].isChecked()
    w.close()
    assert prefs.read_start().choices.strategy == "vertex"      # a flag is not saved


@pytest.mark.slow
def test_the_strategy_is_remembered_and_a_bad_one_reset(qtbot):
    prefs.write_choice("strategy", "edge")
    assert prefs.read_start().choices.strategy == "edge"
    w = MainWindow()
    qtbot.addWidget(w)
    assert w.controller.choices.strategy == "edge"
    w.close()
    prefs.settings().setValue("strategy", "diagonal")
    start = prefs.read_start()
    assert start.choices.strategy == "vertex" and start.reset == ("strategy",)


@pytest.mark.slow
def test_the_strategy_flag_wins_for_the_run_and_is_not_saved(qtbot):
    prefs.write_choice("strategy", "edge")
    w = cli.open_window(cli.parse_args(["--strategy", "vertex"]))
    qtbot.addWidget(w)
    assert w.controller.choices.strategy == "vertex"
    w.close()
    assert prefs.read_start().choices.strategy == "edge"


# -- an output that cannot be written ----------------------------------------------------------
@pytest.mark.slow
@pytest.mark.skipif(not os.path.isfile("/proc/version"), reason="no /proc/version here")
def test_export_json_to_proc_version_says_why(capsys):
    before = Path("/proc/version").read_text(encoding="utf-8")
    line = error_of(capsys, "--export-json", "/proc/version")
    assert line == ("durer: /proc/version: cannot write it: /proc holds the kernel's "
                    "process information, where no file can be made or replaced")
    assert Path("/proc/version").read_text(encoding="utf-8") == before
    r = run_main("--export-json", "/proc/version")
    assert r.returncode == 2 and one_line_error(r.stderr) == line
    assert "No such file or directory" not in r.stderr


@pytest.mark.slow
def test_a_missing_folder_a_file_for_a_folder_and_a_folder_for_a_file(capsys, tmp_path):
    (tmp_path / "f").write_text("keep", encoding="utf-8")
    for out, why in ((tmp_path / "no" / "d.json", f"the folder {tmp_path / 'no'} does not "
                                                  "exist"),
                     (tmp_path / "f" / "d.json", f"{tmp_path / 'f'} is not a folder"),
                     (tmp_path, "it is a folder")):
        line = error_of(capsys, "--export-json", str(out))
        assert line == f"durer: {out}: cannot write it: {why}"
    line = error_of(capsys, "--snapshot", str(tmp_path / "no" / "s.png"))
    assert line == f"durer: {tmp_path / 'no' / 's.png'}: cannot write it: the folder " \
                   f"{tmp_path / 'no'} does not exist"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f"]


@pytest.mark.skipif(sys.platform == "win32" or os.geteuid() == 0,
                    reason="the superuser may write anywhere")
def test_a_read_only_file_and_folder_say_permission(capsys, tmp_path):
    folder = tmp_path / "ro"
    folder.mkdir()
    (folder / "d.json").write_text("old", encoding="utf-8")
    folder.chmod(0o555)
    try:
        line = error_of(capsys, "--export-json", str(folder / "d.json"))
        assert line == (f"durer: {folder / 'd.json'}: cannot write it: you may not make "
                        f"files in {folder} (Permission denied)")
    finally:
        folder.chmod(0o755)
    assert (folder / "d.json").read_text(encoding="utf-8") == "old"


@pytest.mark.parametrize("code, why", [
    (errno.EROFS, "{folder} is on a read-only file system"),
    (errno.ENOSPC, "there is no room left on the disk of {folder} (No space left on device)"),
    (errno.ENOENT, "no new file can be made in {folder} (No such file or directory), and "
                   "the output is written to a new file there before it replaces the old "
                   "one"),
    (errno.EACCES, "you may not make files in {folder} (Permission denied)"),
    (errno.EIO, "Input/output error"),
])
def test_the_reason_names_what_the_system_said(tmp_path, code, why):
    """For errors a test cannot provoke: the words for what the system said, about a
    file that exists in a folder that exists."""
    path = tmp_path / "d.json"
    path.write_text("old", encoding="utf-8")
    e = OSError(code, os.strerror(code))
    assert cli.cannot_write(str(path), e) == \
        f"{path}: cannot write it: {why.format(folder=tmp_path)}"


def test_file_system_of():
    if not os.path.isfile("/proc/self/mountinfo"):
        assert cli.file_system_of("/") is None
        return
    assert cli.file_system_of("/proc") == "proc"
    assert cli.file_system_of("/proc/self") == "proc"
    assert cli.file_system_of("/") not in (None, "proc")


# -- --help and the documentation (docs/window.md) ------------------------------------------
def test_help_and_the_docs_say_the_new_flags(capsys):
    assert cli.main(["--help"]) == 0
    text = capsys.readouterr().out
    page = Path(cli.__file__).resolve().parents[1] / "docs" / "window.md"
    text_of_page = page.read_text(encoding="utf-8")
    table = text_of_page.split("\n## Command line\n", 1)[1].split("\n## Without a screen\n")[0]
    for flag in ("--window XMIN,XMAX,YMIN,YMAX", "--near N", "--far F", "--scale MM",
                 "--strategy {vertex,edge}"):
        assert flag in text
    for flag in ("`--window XMIN,XMAX,YMIN,YMAX`", "`--near N`", "`--far F`",
                 "`--scale MM`", "`--strategy S`"):
        assert f"| {flag} |" in table
