"""A scene before encoding: nodes and stated relations, validated, not yet featurised.

Loaders (scene files, ScanNet, generators) produce a ``SceneSpec``; ``build_graph``
turns it into a ``SceneGraph`` with one encoder set. Keeping the two apart lets a
benchmark load thousands of scenes cheaply and encode only the ones it uses.
"""

from __future__ import annotations

from dataclasses import dataclass

from ovsg.encoders.encoder_set import EncoderSet
from ovsg.graph.scene_graph import Node, Relation, SceneGraph


@dataclass(frozen=True)
class SceneSpec:
    name: str
    nodes: list[Node]
    relations: list[Relation]

    def build(self, encoders: EncoderSet) -> SceneGraph:
        return SceneGraph(self.nodes, self.relations, encoders, name=self.name)
