"""app.components: the Qt-free part of the window.

The controller, its state and caches, the table of display options, the hover index,
the tooltips' and messages' wording, the file formats and the command line's checks.
Nothing here imports Qt (tests/app/test_layering.py checks every module); the widgets
around it live one level up, in app/.
"""
