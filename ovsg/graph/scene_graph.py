"""The scene graph G_s: typed nodes with features and boxes, explicit relations, spatial lookup.

Spatial relations between scene nodes are not stored: any two nodes' boxes form a
pose pair that a spatial scorer reads at query time. What is stored is what the
user said (abstract relations such as "Zoro likes the mug") and the features of
every node, encoded once when the graph is built: each distinct label once (a building
repeats a few dozen labels 100,000 times), and apart from them the instance features
(CLIP-aligned, from the scan) of the nodes that carry one.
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


class InstanceEncoder(FeatureEncoder, Protocol):
    """A text encoder of an image-text model, whose text features compare with instance features.

    ``logit_scale`` is the model's trained temperature (CLIP: 100): how many nats of its zero-shot
    softmax one unit of cosine is worth.
    """

    logit_scale: float


class GraphEncoders(Protocol):
    """The encoders a scene graph and its queries share, by role (``ovsg.encoders.EncoderSet`` is one).

    The graph layer sits below the encoders, so it names only what the graph and the engine call.
    """

    def for_node_type(self, type_name: str) -> FeatureEncoder: ...

    def for_relation_type(self, type_name: str) -> FeatureEncoder: ...

    def for_instance_features(self) -> InstanceEncoder | None: ...


@dataclass(frozen=True, eq=False)
class Node:
    """One entity. ``key`` is ``str(id)``, the form every lookup uses."""

    id: int | str
    type: str
    text: str
    box: np.ndarray  # (6,) min xyz, max xyz
    facing: np.ndarray | None = None  # (2,) unit xy direction the node's front faces, if known
    feature: np.ndarray | None = None  # (D,) instance feature in the instance encoder's (CLIP) space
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


@dataclass(frozen=True)
class LabelTable:
    """The distinct texts of one type's nodes and their text features.

    Shapes:
        texts: (U,); features: (U, D) unit rows; of_node: (N_t,) index into ``texts`` of each node,
        aligned with ``SceneGraph.of_type``.
    """

    texts: tuple[str, ...]
    features: np.ndarray
    of_node: np.ndarray


@dataclass(frozen=True)
class InstanceFeatures:
    """The instance features of one type's nodes that carry one, and how well each fits its own label.

    Shapes:
        rows: (F,) positions in ``SceneGraph.of_type`` of the nodes with a feature; features: (F, D)
        unit rows; label_fit: (F,) cosine of each feature with the instance encoder's text feature of
        the node's label (what "exactly its label" scores, the reference a query name is read against).
    """

    rows: np.ndarray
    features: np.ndarray
    label_fit: np.ndarray
    #: The instance encoder's ``logit_scale`` and ``encoder_id``.
    logit_scale: float
    encoder_id: str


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
        self.boxes = _checked_boxes(nodes, name)  # (N, 6)
        type_names = {t: node_type(t).name for t in {n.type for n in nodes}}  # raises on an unregistered type
        node_types = np.array([type_names[n.type] for n in nodes], dtype=object)  # (N,)
        self.centers = centers(self.boxes)  # (N, 3)
        self.facing = np.full((len(nodes), 2), np.nan)  # (N, 2), NaN where unknown
        self.colors = np.full((len(nodes), 3), np.nan)  # (N, 3) sRGB 0-255, NaN where unknown
        for i, n in enumerate(nodes):
            if n.facing is not None:
                self.facing[i] = n.facing
            if n.color is not None:
                self.colors[i] = n.color
        self.types = sorted(set(type_names.values()))
        self._of_type = {t: np.flatnonzero(node_types == t) for t in self.types}
        self.type_code = np.empty(len(nodes), dtype=np.int64)  # (N,) position of the node's type in ``types``
        self.row_in_type = np.empty(len(nodes), dtype=np.int64)  # (N,) row of the node in ``features(type)``
        for code, t in enumerate(self.types):
            self.type_code[self._of_type[t]] = code
            self.row_in_type[self._of_type[t]] = np.arange(len(self._of_type[t]))
        self._labels = {t: self._encode_labels(t) for t in self.types}
        self._instance = {t: self._instance_features(t) for t in self.types}
        self._warn_unread_features()
        self.relations = self._relation_tables(relations)

    # ----------------------------------------------------------------- building
    def _encode_labels(self, type_name: str) -> LabelTable:
        """Each distinct text of one type's nodes encoded once."""
        texts = [self.nodes[i].text for i in self._of_type[type_name]]
        distinct, of_node = np.unique(np.array(texts, dtype=object), return_inverse=True)
        features = unit_rows(self.encoders.for_node_type(type_name).encode(list(distinct)))
        return LabelTable(tuple(distinct), features, of_node.astype(np.int64))

    def _instance_features(self, type_name: str) -> InstanceFeatures | None:
        """The type's instance features with their label fits; None when none is given or no encoder reads them."""
        idx = self._of_type[type_name]
        rows = np.array([r for r, i in enumerate(idx) if self.nodes[i].feature is not None], dtype=np.int64)
        encoder = self.encoders.for_instance_features()
        if len(rows) == 0 or encoder is None:
            return None
        for r in rows:
            given = self.nodes[idx[r]].feature
            if given.shape != (encoder.dim,):
                raise ValueError(
                    f"scene {self.name!r}, node {self.nodes[idx[r]].id!r}: its feature has {given.size} numbers but "
                    f"the instance encoder {encoder.encoder_id} makes {encoder.dim}-d features; use the CLIP model "
                    "the features were made with (--clip-model, --clip-checkpoint)"
                )
        features = unit_rows(np.stack([self.nodes[idx[r]].feature for r in rows]))  # (F, D)
        labels = self._labels[type_name]
        own = labels.of_node[rows]  # (F,) each node's label
        texts = unit_rows(encoder.encode(list(labels.texts)))  # (U, D) in the instance encoder's space
        label_fit = np.einsum("fd,fd->f", features, texts[own])
        return InstanceFeatures(rows, features, label_fit, float(encoder.logit_scale), encoder.encoder_id)

    def _warn_unread_features(self) -> None:
        """Say so when nodes carry instance features that no encoder reads (they are matched by label)."""
        if self.encoders.for_instance_features() is not None:
            return
        carried = sum(1 for n in self.nodes if n.feature is not None)
        if carried:
            log.warning(
                "scene %r: %d node(s) carry an instance feature, which no instance encoder reads; they are matched "
                "by label (ovsg ground --encoder clip --clip-checkpoint PATH reads them)",
                self.name,
                carried,
            )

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

    def labels(self, type_name: str) -> LabelTable:
        """The distinct labels of a type's nodes and their text features (empty when the scene has none)."""
        name = node_type(type_name).name
        if name not in self._labels:
            dim = self.encoders.for_node_type(name).dim
            return LabelTable((), np.zeros((0, dim), dtype=np.float32), np.zeros(0, dtype=np.int64))
        return self._labels[name]

    def instance_features(self, type_name: str) -> InstanceFeatures | None:
        """The instance features of a type's nodes, or None (none given, or no instance encoder)."""
        return self._instance.get(node_type(type_name).name)

    def __repr__(self) -> str:
        counts = ", ".join(f"{len(self._of_type[t])} {t}" for t in self.types)
        return f"SceneGraph({self.name!r}: {counts}; {sum(len(t.texts) for t in self.relations.values())} relations)"


def _checked_boxes(nodes: list[Node], scene: str) -> np.ndarray:
    """Every node's box, stacked; the first unusable one (``box_problem``) is an error naming its node.

    Checked as one array: a 100,000-object building is checked in milliseconds. Shapes: returns (N, 6).
    """
    wrong = [n for n in nodes if np.shape(n.box) != (6,)]
    if not wrong:
        boxes = np.stack([n.box for n in nodes]).astype(np.float64)
        usable = np.all(np.isfinite(boxes), axis=1) & np.all(boxes[:, 3:] - boxes[:, :3] > 0, axis=1)
        wrong = [nodes[i] for i in np.flatnonzero(~usable)[:1]]
    if wrong:
        raise ValueError(f"scene {scene!r}, node {wrong[0].id!r}: {box_problem(np.asarray(wrong[0].box))}")
    return boxes


def _group(values: np.ndarray) -> dict[int, np.ndarray]:
    """Positions of each distinct value. Shapes: values (R,) -> {value: (k,) positions}."""
    order = np.argsort(values, kind="stable")
    uniq, starts = np.unique(values[order], return_index=True)
    return {int(u): part for u, part in zip(uniq, np.split(order, starts[1:]))}
