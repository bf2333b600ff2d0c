"""The scene graph G_s: typed nodes with features and boxes, explicit relations, spatial lookup.

Spatial relations between scene nodes are not stored: any two nodes' boxes form a
pose pair that a spatial scorer reads at query time. What is stored is what the
user said (abstract relations such as "Zoro likes the mug") and the features of
every node, encoded once when the graph is built.
"""

from __future__ import annotations

import logging
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from ovsg.graph.box import box_problem, centers
from ovsg.graph.predicates import canonical_predicate
from ovsg.graph.types import node_type, relation_type
from ovsg.graph.vectors import unit_rows

log = logging.getLogger(__name__)


class FeatureEncoder(Protocol):
    """What the graph needs of a text encoder (``ovsg.encoders.TextEncoder`` is one)."""

    encoder_id: str
    dim: int

    def encode(self, texts: Sequence[str]) -> np.ndarray: ...

    def encode_one(self, text: str) -> np.ndarray: ...


class GraphEncoders(Protocol):
    """The encoders a scene graph and its queries share, by role (``ovsg.encoders.EncoderSet`` is one).

    The graph layer sits below the encoders, so it names only what the graph and the engine call.
    """

    def for_node_type(self, type_name: str) -> FeatureEncoder: ...

    def for_relation_type(self, type_name: str) -> FeatureEncoder: ...


@dataclass(frozen=True, eq=False)
class Node:
    """One entity. ``key`` is ``str(id)``, the form every lookup uses."""

    id: int | str
    type: str
    text: str
    box: np.ndarray  # (6,) min xyz, max xyz
    facing: np.ndarray | None = None  # (2,) unit xy direction the node's front faces, if known
    feature: np.ndarray | None = None  # (D,) instance feature in the object encoder's space
    points: np.ndarray | None = None  # (P,) point indices into the scan, for IoU_3D
    color: np.ndarray | None = None  # (3,) mean sRGB colour, 0-255, if known

    @property
    def key(self) -> str:
        return str(self.id)


@dataclass(frozen=True)
class Relation:
    """A relation the user stated: ``subject --predicate [type]--> object`` (node keys)."""

    subject: str
    predicate: str
    object: str
    type: str = "abstract"


@dataclass
class RelationTable:
    """All stated relations of one type, as arrays for vectorised lookup.

    Shapes:
        subject, object: (R,) node indices; features: (R, D) unit rows.
    """

    subject: np.ndarray
    object: np.ndarray
    features: np.ndarray
    texts: list[str]
    by_subject: dict[int, np.ndarray] = field(default_factory=dict)
    by_object: dict[int, np.ndarray] = field(default_factory=dict)


class SceneGraph:
    """Nodes, their features per type and the stated relations, ready for matching."""

    def __init__(
        self,
        nodes: list[Node],
        relations: list[Relation],
        encoders: GraphEncoders,
        name: str = "scene",
    ) -> None:
        if not nodes:
            raise ValueError(f"scene {name!r} has no nodes: nothing to ground a query in")
        self.name = name
        self.nodes = nodes
        self.encoders = encoders
        self.index = {node.key: i for i, node in enumerate(nodes)}
        if len(self.index) != len(nodes):
            dup = [k for k, c in Counter(n.key for n in nodes).items() if c > 1]
            raise ValueError(f"scene {name!r}: duplicate node ids {dup}")
        for node in nodes:
            problem = box_problem(node.box)
            if problem:
                raise ValueError(f"scene {name!r}, node {node.id!r}: {problem}")
            node_type(node.type)  # raises on an unregistered type

        self.boxes = np.stack([n.box for n in nodes]).astype(np.float64)  # (N, 6)
        self.centers = centers(self.boxes)  # (N, 3)
        self.facing = np.full((len(nodes), 2), np.nan)  # (N, 2), NaN where unknown
        self.colors = np.full((len(nodes), 3), np.nan)  # (N, 3) sRGB 0-255, NaN where unknown
        for i, n in enumerate(nodes):
            if n.facing is not None:
                self.facing[i] = n.facing
            if n.color is not None:
                self.colors[i] = n.color
        self.types = sorted({node_type(n.type).name for n in nodes})
        self._of_type = {
            t: np.array([i for i, n in enumerate(nodes) if node_type(n.type).name == t], dtype=np.int64)
            for t in self.types
        }
        self.type_code = np.empty(len(nodes), dtype=np.int64)  # (N,) position of the node's type in ``types``
        self.row_in_type = np.empty(len(nodes), dtype=np.int64)  # (N,) row of the node in ``features(type)``
        for code, t in enumerate(self.types):
            self.type_code[self._of_type[t]] = code
            self.row_in_type[self._of_type[t]] = np.arange(len(self._of_type[t]))
        self._features = {t: self._encode_type(t) for t in self.types}
        self.relations = self._relation_tables(relations)

    # ----------------------------------------------------------------- building
    def _encode_type(self, type_name: str) -> np.ndarray:
        """Unit features of every node of one type, rows aligned with ``of_type(type_name)``."""
        idx = self._of_type[type_name]
        encoder = self.encoders.for_node_type(type_name)
        rows = encoder.encode([self.nodes[i].text for i in idx])
        for r, i in enumerate(idx):
            given = self.nodes[i].feature
            if given is None:
                continue
            if given.shape != (encoder.dim,):
                raise ValueError(
                    f"scene {self.name!r}, node {self.nodes[i].id!r}: feature has {given.size} numbers "
                    f"but the {type_name} encoder {encoder.encoder_id} makes {encoder.dim}-d features"
                )
            rows[r] = given
        return unit_rows(rows)

    def _relation_tables(self, relations: list[Relation]) -> dict[str, RelationTable]:
        by_type: dict[str, list[Relation]] = {}
        for rel in relations:
            for end in (rel.subject, rel.object):
                if end not in self.index:
                    raise ValueError(
                        f"scene {self.name!r}: relation '{rel.subject} {rel.predicate} {rel.object}' "
                        f"names node {end!r}, which is not in the scene"
                    )
            if relation_type(rel.type).encoder == "pose":
                raise ValueError(
                    f"scene {self.name!r}: relation '{rel.subject} {rel.predicate} {rel.object}' is "
                    f"{rel.type}; spatial relations come from the boxes, state only abstract ones"
                )
            by_type.setdefault(relation_type(rel.type).name, []).append(rel)
        tables = {}
        for type_name, rels in by_type.items():
            texts = [r.predicate for r in rels]
            canonical = [canonical_predicate(t) for t in texts]
            table = RelationTable(
                subject=np.array([self.index[r.subject] for r in rels], dtype=np.int64),
                object=np.array([self.index[r.object] for r in rels], dtype=np.int64),
                features=unit_rows(self.encoders.for_relation_type(type_name).encode(canonical)),
                texts=texts,
            )
            table.by_subject = _group(table.subject)
            table.by_object = _group(table.object)
            tables[type_name] = table
        return tables

    # ----------------------------------------------------------------- lookup
    def __len__(self) -> int:
        return len(self.nodes)

    def of_type(self, type_name: str) -> np.ndarray:
        """Indices of the nodes of a type (empty when the scene has none). Shapes: (N_t,)."""
        return self._of_type.get(node_type(type_name).name, np.zeros(0, dtype=np.int64))

    def features(self, type_name: str) -> np.ndarray:
        """Shapes: (N_t, D) unit rows aligned with ``of_type(type_name)``."""
        name = node_type(type_name).name
        if name not in self._features:
            return np.zeros((0, self.encoders.for_node_type(name).dim), dtype=np.float32)
        return self._features[name]

    def __repr__(self) -> str:
        counts = ", ".join(f"{len(self._of_type[t])} {t}" for t in self.types)
        return f"SceneGraph({self.name!r}: {counts}; {sum(len(t.texts) for t in self.relations.values())} relations)"


def _group(values: np.ndarray) -> dict[int, np.ndarray]:
    """Positions of each distinct value. Shapes: values (R,) -> {value: (k,) positions}."""
    order = np.argsort(values, kind="stable")
    uniq, starts = np.unique(values[order], return_index=True)
    return {int(u): part for u, part in zip(uniq, np.split(order, starts[1:]))}
