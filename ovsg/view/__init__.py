"""The 3D viewer: a plotly figure of a scene and an answer, as an offline page or a PNG (the view extra)."""
