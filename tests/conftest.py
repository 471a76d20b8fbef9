"""Shared test set-up.  Qt must run offscreen, and that must be set before any Qt
module is imported, so it happens here, first."""

import os

os.environ["QT_QPA_PLATFORM"] = "offscreen"
os.environ.setdefault("QT_LOGGING_RULES", "qt.qpa.fonts.warning=false")
