"""The pictures of the documentation can be made again: every command a page gives
beside a picture (docs/figures.py finds them) still parses, names files that exist,
and writes into docs/ a picture the pages show."""

import importlib.util
from pathlib import Path

import pytest

from app import cli

ROOT = Path(__file__).resolve().parents[2]


def _figures():
    spec = importlib.util.spec_from_file_location("figures", ROOT / "docs" / "figures.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


COMMANDS = _figures().commands()


def test_the_pages_say_how_their_pictures_are_made():
    # the README's picture and the room's among them
    assert "docs/screenshot.png" in COMMANDS and "docs/room-lute.png" in COMMANDS
    assert len(COMMANDS) >= 10


@pytest.mark.parametrize("picture", sorted(COMMANDS))
def test_a_pictures_command_parses_and_names_what_is_there(picture):
    argv = COMMANDS[picture]
    args = cli.parse_args(argv)
    assert args.snapshot == picture
    for word in argv:
        if word.startswith(("models/", "examples/")):
            assert (ROOT / word.split(":")[0]).is_file(), word
    assert (ROOT / picture).is_file(), f"{picture} is not made yet"
