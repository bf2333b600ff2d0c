"""What a scene calls its entities: the offline parser reads a word as an agent or region by it."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from ovsg.graph.scene_graph import Node, SceneGraph
from ovsg.graph.types import node_type
from ovsg.scenes.spec import SceneSpec


def _names(values: Iterable[str]) -> frozenset[str]:
    return frozenset(" ".join(v.lower().split()) for v in values if v.strip())


@dataclass(frozen=True)
class SceneVocabulary:
    """Agent names, region names and object labels of one scene, lower-cased.

    A parser consults it to decide what a word refers to ("Zoro" is an agent, "den" a
    region); names need not be in it, since the query is matched by features anyway.
    """

    agents: frozenset[str] = frozenset()
    regions: frozenset[str] = frozenset()
    objects: frozenset[str] = frozenset()

    def __post_init__(self) -> None:
        for field in ("agents", "regions", "objects"):
            object.__setattr__(self, field, _names(getattr(self, field)))

    @classmethod
    def from_nodes(cls, nodes: Iterable[Node]) -> SceneVocabulary:
        by_type: dict[str, list[str]] = {"agent": [], "region": [], "object": []}
        for node in nodes:
            by_type.setdefault(node_type(node.type).name, []).append(node.text)
        return cls(frozenset(by_type["agent"]), frozenset(by_type["region"]), frozenset(by_type["object"]))

    @classmethod
    def from_graph(cls, graph: SceneGraph) -> SceneVocabulary:
        return cls.from_nodes(graph.nodes)

    @classmethod
    def from_spec(cls, spec: SceneSpec) -> SceneVocabulary:
        return cls.from_nodes(spec.nodes)

    def type_of(self, name: str) -> str | None:
        """The node type the scene gives ``name``, or None when the scene does not name it."""
        key = " ".join(name.lower().split())
        for type_name, names in (("agent", self.agents), ("region", self.regions), ("object", self.objects)):
            if key in names:
                return type_name
        return None

    def multiword_names(self) -> frozenset[str]:
        """Names of several words, which the parser keeps together ("espresso machine")."""
        return frozenset(n for n in self.agents | self.regions | self.objects if " " in n)
