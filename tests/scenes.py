"""models/generate.py, the generator of the big scenes (a script, not a package), as a
module for the tests: `from ..scenes import generate`."""

import importlib.util
from pathlib import Path

MODELS = Path(__file__).resolve().parent.parent / "models"

_spec = importlib.util.spec_from_file_location("generate", MODELS / "generate.py")
generate = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(generate)
