"""The viewer's figure: a scene's boxes, agents and regions, the ranked results, and why each matched.

One plotly figure is the single source of what is drawn: the page shows it in 3D, the PNG draws
its traces seen from above. Each result's explanation (matched anchors, a line per relation with
its partial scores) is a group of traces tagged ``meta = {"explains": rank}``; the page shows one
group at a time. A relation's line is numbered at its middle; the trace tagged ``"part": "scores"``
holds the captions (relation and partial scores) in that order as ``hovertext``.
The explanation is read by walking the dict ``GroundingResult.to_dict`` gives:
any entry with ``matched`` (and ``matched2``) is a relation, and entries nested under a matched
anchor are drawn from that anchor, so query trees need no change here.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np
import plotly.graph_objects as go

from ovsg.graph.scene_graph import Node
from ovsg.scenes import SceneSpec

#: Box edges as pairs of corner indices (corner bits: x, y, z from min to max).
_EDGES = [(a, b) for a in range(8) for b in range(8) if a < b and bin(a ^ b).count("1") == 1]
SCENE_GREY = "rgba(120, 120, 120, 0.55)"
REGION_COLOUR = "rgba(70, 130, 180, 0.35)"
AGENT_COLOUR = "#8e44ad"
#: Rank 1 first; later ranks fade.
RANK_COLOURS = ("#e41a1c", "#ff7f00", "#e6ab02", "#a6761d", "#666666")
ANCHOR_COLOUR = "#1b9e77"


@dataclass(frozen=True)
class Relation:
    """One matched relation of an explanation: drawn from ``source`` to the matched anchor(s)."""

    source: str
    anchors: tuple[str, ...]
    caption: str


def box_lines(boxes: np.ndarray) -> tuple[list[float | None], ...]:
    """Wireframes of boxes as one line trace (``None`` between segments). Shapes: boxes (N, 6)."""
    xs: list[float | None] = []
    ys: list[float | None] = []
    zs: list[float | None] = []
    for box in boxes:
        corners = [[box[3 * ((i >> axis) & 1) + axis] for axis in range(3)] for i in range(8)]
        for a, b in _EDGES:
            for axis, out in enumerate((xs, ys, zs)):
                out.extend([float(corners[a][axis]), float(corners[b][axis]), None])
    return xs, ys, zs


def centre(node: Node) -> np.ndarray:
    """Shapes: (3,)."""
    return (node.box[:3] + node.box[3:]) / 2


def relations_of(explanation: dict[str, Any], source: str) -> Iterator[Relation]:
    """Every matched relation under ``explanation``, each from the node it hangs off (see the module doc)."""
    for entry in _entries(explanation):
        anchors = tuple(str(entry[k]["id"]) for k in ("matched", "matched2") if isinstance(entry.get(k), dict))
        if anchors:
            yield Relation(source, anchors, _caption(entry))
        nested = {k: v for k, v in entry.items() if k not in ("matched", "matched2")}
        yield from relations_of(nested, anchors[0] if anchors else source)


def _entries(value: Any) -> Iterator[dict[str, Any]]:
    """The dicts directly inside a dict or list (one level: each is then walked by ``relations_of``)."""
    children = value.values() if isinstance(value, dict) else value if isinstance(value, list) else ()
    for child in children:
        if isinstance(child, dict):
            yield child
        elif isinstance(child, list):
            yield from _entries(child)


def _caption(entry: dict[str, Any]) -> str:
    """``query`` and the partial scores of one relation: what the page and the PNG label the line with."""
    parts = [str(entry.get("relation", entry.get("query", "")))]
    for key, short in (("node_likelihood", "node"), ("edge_likelihood", "edge"), ("negated_likelihood", "holds")):
        if isinstance(entry.get(key), int | float):
            parts.append(f"{short} {entry[key]:.3f}")
    query = entry.get("query")
    return f"{query}: " + ", ".join(parts) if query else ", ".join(parts)


def scene_traces(spec: SceneSpec) -> list[go.Scatter3d]:
    """Objects as grey wireframes with labels, regions as blue wireframes, agents as purple diamonds."""
    traces = []
    for kind, colour, width in (("object", SCENE_GREY, 2), ("region", REGION_COLOUR, 3)):
        nodes = [n for n in spec.nodes if n.type == kind]
        if not nodes:
            continue
        xs, ys, zs = box_lines(np.stack([n.box for n in nodes]))
        traces.append(
            go.Scatter3d(
                x=xs, y=ys, z=zs, mode="lines", line={"color": colour, "width": width}, name=f"{kind}s",
                hoverinfo="skip",
            )
        )  # fmt: skip
        tops = np.stack([[*centre(n)[:2], n.box[5]] for n in nodes])
        traces.append(
            go.Scatter3d(
                x=tops[:, 0], y=tops[:, 1], z=tops[:, 2], mode="text" if kind == "object" else "markers+text",
                text=[n.text for n in nodes], hovertext=[f"{n.text} (id {n.id}, {n.type})" for n in nodes],
                hoverinfo="text", textfont={"size": 10, "color": "#444" if kind == "object" else "steelblue"},
                marker={"size": 2, "color": colour}, name=f"{kind} labels", showlegend=False,
            )
        )  # fmt: skip
    agents = [n for n in spec.nodes if n.type not in ("object", "region")]
    if agents:
        at = np.stack([centre(n) for n in agents])
        traces.append(
            go.Scatter3d(
                x=at[:, 0], y=at[:, 1], z=at[:, 2], mode="markers+text", text=[n.text for n in agents],
                hovertext=[f"{n.text} (id {n.id}, {n.type})" for n in agents], hoverinfo="text",
                marker={"symbol": "diamond", "size": 6, "color": AGENT_COLOUR}, textfont={"color": AGENT_COLOUR},
                name="agents",
            )
        )  # fmt: skip
    return traces


def answer_figure(spec: SceneSpec, document: dict[str, Any], selected: int = 0) -> go.Figure:
    """The scene, the ranked results of a ``/ground`` document, and the explanation of result ``selected``."""
    nodes = {n.key: n for n in spec.nodes}
    results = [r for r in document.get("results", []) if str(r.get("id")) in nodes]
    traces = scene_traces(spec)
    for rank, result in enumerate(results):
        node, colour = nodes[str(result["id"])], RANK_COLOURS[min(rank, len(RANK_COLOURS) - 1)]
        xs, ys, zs = box_lines(node.box[None])
        label = f"#{rank + 1} {node.text} ({result['score']:.3f})"
        traces.append(
            go.Scatter3d(
                x=xs, y=ys, z=zs, mode="lines", line={"color": colour, "width": 8 if rank == 0 else 5},
                name=label, hoverinfo="name", meta={"rank": rank},
            )
        )  # fmt: skip
        traces.extend(_explanation_traces(nodes, result, rank, visible=rank == selected))
    figure = go.Figure(traces)
    title = document.get("query", spec.name)
    figure.update_layout(
        title={"text": f"{title}<br><sup>{document.get('method', '')}: {spec.name}</sup>", "x": 0.02},
        scene={
            "aspectmode": "data",
            "xaxis_title": "x (m)",
            "yaxis_title": "y (m)",
            "zaxis_title": "z (m)",
            "camera": {"eye": {"x": -0.4, "y": -1.5, "z": 1.2}},
        },
        legend={"itemsizing": "constant", "bgcolor": "rgba(255,255,255,0.7)"},
        margin={"l": 0, "r": 0, "t": 60, "b": 0},
        meta={"scene": spec.name, "results": len(results)},
    )
    return figure


def _explanation_traces(nodes: dict[str, Node], result: dict[str, Any], rank: int, visible: bool) -> list[go.Scatter3d]:
    """Matched anchors (green wireframes) and a line per relation, captioned with its partial scores."""
    relations = [
        r for r in relations_of(result.get("explanation", {}), str(result["id"]))
        if r.source in nodes and all(a in nodes for a in r.anchors)
    ]  # fmt: skip
    if not relations:
        return []
    anchors = sorted({a for r in relations for a in r.anchors})
    xs, ys, zs = box_lines(np.stack([nodes[a].box for a in anchors]))
    lx: list[float | None] = []
    ly: list[float | None] = []
    lz: list[float | None] = []
    mids, captions = [], []
    for r in relations:
        start = centre(nodes[r.source])
        for a in r.anchors:
            end = centre(nodes[a])
            lx.extend([start[0], end[0], None])
            ly.extend([start[1], end[1], None])
            lz.extend([start[2], end[2], None])
            mids.append((start + end) / 2)
            captions.append(r.caption)
    mid = np.stack(mids)
    meta = {"explains": rank}
    return [
        go.Scatter3d(
            x=xs, y=ys, z=zs, mode="lines", line={"color": ANCHOR_COLOUR, "width": 6}, visible=visible, meta=meta,
            name=f"#{rank + 1}: matched anchors", hoverinfo="name",
        ),
        go.Scatter3d(
            x=lx, y=ly, z=lz, mode="lines", line={"color": ANCHOR_COLOUR, "width": 4, "dash": "dash"},
            visible=visible, meta=meta, name=f"#{rank + 1}: relations", hoverinfo="skip",
        ),
        go.Scatter3d(
            x=mid[:, 0], y=mid[:, 1], z=mid[:, 2], mode="markers+text", text=[str(i + 1) for i in range(len(mid))],
            hovertext=captions, hoverinfo="text", marker={"size": 4, "color": ANCHOR_COLOUR},
            textfont={"size": 13, "color": ANCHOR_COLOUR}, visible=visible, meta={**meta, "part": "scores"},
            name=f"#{rank + 1}: partial scores", showlegend=False,
        ),
    ]  # fmt: skip
