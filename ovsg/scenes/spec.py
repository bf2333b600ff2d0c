"""A scene before encoding: nodes and stated relations, validated, not yet featurised.

Loaders (scene files, ScanNet, generators) produce a ``SceneSpec``; ``build_graph``
turns it into a ``SceneGraph`` with one encoder set. Keeping the two apart lets a
benchmark load thousands of scenes cheaply and encode only the ones it uses.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass

from ovsg.encoders.encoder_set import EncoderSet
from ovsg.graph.scene_graph import Node, Relation, SceneGraph
from ovsg.graph.types import node_type


@dataclass(frozen=True)
class SceneSpec:
    name: str
    nodes: list[Node]
    relations: list[Relation]

    def build(self, encoders: EncoderSet) -> SceneGraph:
        return SceneGraph(self.nodes, self.relations, encoders, name=self.name)

    def listing(self, label: str | None = None) -> list[dict[str, object]]:
        """Every node (or those whose label or name is ``label``, any case) with id, type, label and box.

        ``color`` ([r, g, b], 0-255) is added where the scene gives one. Needs no encoder.
        """
        wanted = None if label is None else " ".join(label.lower().split())
        rows: list[dict[str, object]] = []
        for n in self.nodes:
            if wanted is not None and " ".join(n.text.lower().split()) != wanted:
                continue
            row: dict[str, object] = {
                "id": n.id,
                "type": node_type(n.type).name,
                "label": n.text,
                "box": {"min": [round(float(v), 4) for v in n.box[:3]], "max": [round(float(v), 4) for v in n.box[3:]]},
            }
            color = getattr(n, "color", None)
            if color is not None:
                row["color"] = [round(float(v), 1) for v in color]
            rows.append(row)
        return rows

    def summary(self) -> dict[str, object]:
        """Counts by type and label and the stated relations, for ``ovsg show`` (needs no encoder)."""
        by_type: dict[str, Counter[str]] = {}
        for n in self.nodes:
            by_type.setdefault(node_type(n.type).name, Counter())[n.text] += 1
        nodes = {n.key: n for n in self.nodes}
        return {
            "name": self.name,
            "nodes": len(self.nodes),
            "by_type": {t: dict(c.most_common()) for t, c in sorted(by_type.items())},
            "relations": [
                f"{nodes[r.subject].text} --{r.predicate} [{r.type}]--> {nodes[r.object].text} ({nodes[r.object].id})"
                for r in self.relations
            ],
        }
