"""``ovsg view --png``: the viewer's figure seen from above, drawn with matplotlib, for papers.

plotly's own static export (kaleido 1.x) drives a Chrome it finds on the machine or downloads,
so it cannot promise to work offline; matplotlib draws the same traces (x, y of every visible
line, marker and label of ``ovsg.view.figure``) with no browser.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import plotly.graph_objects as go


def write_png(figure: go.Figure, path: str | Path, dpi: int = 200) -> None:
    """Top view (x right, y up) of the figure's visible traces."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9, 6), dpi=dpi)
    for trace in figure.data:
        if trace.visible is False:
            continue
        x = [float("nan") if v is None else v for v in trace.x]
        y = [float("nan") if v is None else v for v in trace.y]
        mode = trace.mode or ""
        colour = _colour(trace.line.color if "lines" in mode else trace.marker.color)
        if "lines" in mode:
            ax.plot(x, y, color=colour, linewidth=(trace.line.width or 2) / 3, label=_legend(trace))
        if "markers" in mode:
            ax.scatter(x, y, color=colour, s=12, marker="D" if trace.marker.symbol == "diamond" else "o", zorder=3)
        if "text" in mode and trace.text is not None:
            tc = _colour(trace.textfont.color) if trace.textfont.color else "#444"
            for xi, yi, label in zip(x, y, trace.text):
                ax.annotate(str(label), (xi, yi), fontsize=6, color=tc, ha="center", va="bottom")
    captions = [
        f"{i}. {c}"
        for t in figure.data
        if t.visible is not False and (t.meta or {}).get("part") == "scores"
        for i, c in enumerate(t.hovertext, start=1)
    ]
    if captions:
        ax.text(0, -0.16, "\n".join(captions), transform=ax.transAxes, fontsize=7, va="top", color="#1b9e77")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    title = figure.layout.title.text or ""
    ax.set_title(title.replace("<br><sup>", "\n").replace("</sup>", ""), fontsize=9)
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        ax.legend(handles, labels, fontsize=6, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.savefig(path, bbox_inches="tight")
    plt.close(fig)


def _legend(trace: go.Scatter3d) -> str | None:
    return trace.name if trace.showlegend is not False and trace.name else None


def _colour(value: object) -> object:
    """plotly's ``rgba(r, g, b, a)`` as matplotlib's (r, g, b, a) in [0, 1]; other colours as they are."""
    if isinstance(value, str) and value.startswith("rgba("):
        r, g, b, a = (float(v) for v in value[5:-1].split(","))
        return (r / 255, g / 255, b / 255, a)
    return value
