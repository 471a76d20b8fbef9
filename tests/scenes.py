"""The tree's paths every test shares, the top (ROOT) and its model files (MODELS), and
models/generate.py, the generator of the big scenes (a script, not a package), as a
module for the tests: `from ..scenes import MODELS, generate`."""

import importlib.util
from pathlib import Path

#: the top of the tree, and the model files it ships
ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "models"

_spec = importlib.util.spec_from_file_location("generate", MODELS / "generate.py")
generate = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(generate)
