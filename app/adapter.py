"""Turns the controller's announcements (plain callbacks, app/components/controller.py) into Qt
signals, so the widgets connect to them like to any other signal and the controller
stays free of Qt."""

from __future__ import annotations

from PySide6.QtCore import QObject, Signal

from .components.controller import Changed, Controller, Note, Picture, Refusal, Rendering


class ControllerSignals(QObject):
    """One signal per kind of announcement; each carries the announcement itself.
    Connections are direct, so a slot runs before the command returns."""

    rendering = Signal(object)     # Rendering: a render is about to start
    picture = Signal(object)       # Picture: adopted; show it
    refused = Signal(object)       # Refusal: nothing changed, and why
    noted = Signal(object)         # Note: a message
    changed = Signal(object)       # Changed: a setting to reflect in the widgets

    def __init__(self, controller: Controller, parent: QObject | None = None):
        super().__init__(parent)
        self._by_kind = {Rendering: self.rendering, Picture: self.picture,
                         Refusal: self.refused, Note: self.noted, Changed: self.changed}
        controller.subscribe(self._emit)

    def _emit(self, event) -> None:
        self._by_kind[type(event)].emit(event)
