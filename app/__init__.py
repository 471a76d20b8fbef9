"""app: the Qt (PySide6) window of the Duerer test bed.

The only Qt code in the project.  It holds no geometry of its own: it draws the
`Drawing` that `durer_core.render(model, view)` returns, on a `GraphPaper` whose scene
units are millimetres with y up.
"""
