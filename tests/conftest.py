"""Shared test set-up.  Qt must run offscreen, and that must be set before any Qt
module is imported, so it happens here, first."""

import os

os.environ["QT_QPA_PLATFORM"] = "offscreen"
os.environ.setdefault("QT_LOGGING_RULES", "qt.qpa.fonts.warning=false")

# Property tests explore new examples on every local run; in CI (CI=true) they run a
# fixed sequence, so that a submission's CI result does not depend on luck.  A bug a
# local run finds is kept in .hypothesis/ and tried first next time.
from hypothesis import settings  # noqa: E402

settings.register_profile("ci", derandomize=True, database=None)
if os.environ.get("CI"):
    settings.load_profile("ci")
