"""Query names read against the scene's own labels: which of this room's kinds does the speaker mean?

A name's feature distance to a label (1 - cosine) is on an absolute scale: "rucksack" is
0.475 from "backpack" and 0.512 from "bed", nearly a tie, although in a room with one
backpack and one bed the backpack is plainly meant. Here a name is scored by a softmax over
the scene's distinct labels of the node's type: the node distance is ``-log p(label | name)``,
with ``p`` proportional to ``exp(-distance / NAME_TEMPERATURE)``, so the best label of the
room gets the most mass and a runner-up 0.07 farther half as much.

Before that, names of one kind are merged: ScanNet's variants ("kitchen cabinets" ->
"kitchen cabinet", ``ovsg/data/scannet_label_synonyms.json``), spaces ("arm chair" /
"armchair") and plural endings ("doors" / "door"). A label of the query name's own kind is an
exact match (distance 0), unless the scene carries the name itself as a label: then that label is
meant (ScanNet labels "kitchen cabinets" apart from "kitchen cabinet", and Sr3D names them apart).

A label also answers to the name of its ScanNet category group (NYU class: "trash can" and
"recycling bin" are a "garbage bin", "tv" a "television", "computer tower" a "computer"),
``GROUP_PENALTY`` farther than the group name itself: "a white bin" (0.67 from "trash can" in
MiniLM, 0.31 from "garbage bin") is the trash can, not the toilet (0.62) or the bucket (0.51).
"""

from __future__ import annotations

import numpy as np
from scipy.special import logsumexp

from ovsg.graph.scene_graph import SceneGraph
from ovsg.word_tables import WordTables

_TABLES = WordTables.packaged("scannet_label_synonyms")
#: ScanNet raw category -> the category it stands for, where they differ.
CANONICAL: dict[str, str] = _TABLES.take("canonical", dict[str, str])
#: ScanNet raw category -> the NYU class of its category group, where they differ.
GROUPS: dict[str, str] = _TABLES.take("groups", dict[str, str])
_TABLES.close()

#: Softmax temperature over the scene's labels, in units of name distance (1 - cosine).
NAME_TEMPERATURE = 0.1
#: How much farther a label is from a name through its group's name than that name is from the group.
#: Above ``GroundingConfig.candidate_margin`` (0.15), so a group never joins the candidates of a
#: label the name names exactly ("chair" keeps to the chairs; office chairs are a "chair" too). On
#: the development sets (commit 3d3f21c) 0.25 moved Nr3D 1 up, 1 down and ScanRefer 2 up, none down;
#: 0.15 moved Nr3D 5 up, 3 down, ScanRefer 3 up, 5 down.
GROUP_PENALTY = 0.25


def kind_key(text: str) -> str:
    """One key per kind of name: ScanNet's category, no spaces, singular ("Kitchen Cabinets": "kitchencabinet")."""
    name = " ".join(text.lower().split())
    name = CANONICAL.get(name, name)
    key = name.replace(" ", "").replace("-", "")
    for plural, singular in (("ies", "y"), ("ves", "f"), ("ches", "ch"), ("shes", "sh"), ("xes", "x"), ("ses", "s")):
        if key.endswith(plural) and len(key) > len(plural) + 2:
            return key[: -len(plural)] + singular
    if key.endswith("s") and not key.endswith("ss") and len(key) > 3:
        return key[:-1]
    return key


class SceneNames:
    """The distinct labels and kinds of a scene's nodes, per type, for reading query names against them.

    Everything is kept per distinct label (``SceneGraph.labels``) and gathered per node, so a
    100,000-object building costs a few dozen string comparisons per name, not 100,000.
    """

    def __init__(self, graph: SceneGraph) -> None:
        self._graph = graph
        self._labels: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}
        self._groups: dict[str, tuple[np.ndarray, np.ndarray]] = {}

    def label_distances(self, type_name: str, query: np.ndarray) -> np.ndarray:
        """Each distinct label's name distance to a query name's feature: to the label, or to its
        group's name plus ``GROUP_PENALTY``, whichever is nearer.

        Shapes: query (D,) unit -> (L,) aligned with ``graph.labels(type_name)``.
        """
        labels = self._graph.labels(type_name)
        dist = 1.0 - labels.features @ query
        rows, features = self._group_features(type_name)
        if len(rows):
            dist[rows] = np.minimum(dist[rows], 1.0 - features @ query + GROUP_PENALTY)
        return dist

    def _group_features(self, type_name: str) -> tuple[np.ndarray, np.ndarray]:
        """Which of the type's labels belong to a named group, and the text features of those groups' names.

        Shapes: (G,) index into ``graph.labels(type_name)``, (G, D).
        """
        if type_name not in self._groups:
            texts = [" ".join(t.lower().split()) for t in self._graph.labels(type_name).texts]
            rows = [i for i, t in enumerate(texts) if t in GROUPS]
            names = [GROUPS[texts[i]] for i in rows]
            encoder = self._graph.encoders.for_node_type(type_name)
            features = np.asarray(encoder.encode(names)) if names else np.zeros((0, encoder.dim))
            self._groups[type_name] = (np.array(rows, dtype=np.int64), features)
        return self._groups[type_name]

    def _labels_of(self, type_name: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The type's distinct labels (lower case, single-spaced), their kind keys, and each node's label.

        Shapes: (L,) labels, (L,) keys, (N_t,) index into the labels.
        """
        if type_name not in self._labels:
            table = self._graph.labels(type_name)
            texts = np.array([" ".join(t.lower().split()) for t in table.texts], dtype=object)
            labels, of_text = np.unique(texts, return_inverse=True) if len(texts) else (texts, np.zeros(0, int))
            keys = np.array([kind_key(t) for t in labels], dtype=object)
            self._labels[type_name] = (labels, keys, of_text.astype(np.int64)[table.of_node])
        return self._labels[type_name]

    def same_kind(self, name: str, type_name: str) -> np.ndarray:
        """Which nodes of the type the name names exactly: its own label when the scene has it, else its kind.

        A scene that carries both "kitchen cabinet" and "kitchen cabinets" means two things by them
        (ScanNet labels a row of cabinets apart from one), so variants merge only when the scene has
        no label that is the name itself. Shapes: (N_t,) bool.
        """
        labels, keys, of_node = self._labels_of(type_name)
        name = " ".join(name.lower().split())
        exact = labels == name
        return (exact if exact.any() else keys == kind_key(name))[of_node]

    def relative(self, type_name: str, dist: np.ndarray) -> np.ndarray:
        """``-log p(label | name)`` per node from its name distance, a softmax over the scene's kinds.

        A node is scored by its own distance; the normaliser counts each distinct label once, at
        its best node's distance. Shapes: dist (N_t,) aligned with ``graph.of_type(type_name)`` -> (N_t,).
        """
        if len(dist) == 0:
            return dist
        labels, _, of_node = self._labels_of(type_name)
        best = np.full(len(labels), np.inf)
        np.minimum.at(best, of_node, dist)
        return dist / NAME_TEMPERATURE + logsumexp(-best / NAME_TEMPERATURE)
