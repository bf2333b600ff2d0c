"""Context-aware grounding: propose candidates by name, re-rank them by their context.

``Grounder.ground`` runs the two stages of METHOD.md. Stage 1 ranks the scene's
nodes of the target's type by feature distance to the target's name. Stage 2
gathers, for every query neighbour, the (candidate, scene node) pairs that could
play it, in one batch per neighbour (nearest matching anchors from a k-d tree for
spatial relations, stated relations for abstract ones), and hands the resulting
``MatchTable`` to the chosen graph scorer.

Edge distances: 1 - dot of word vectors for stated (abstract) relations, as in the paper;
for spatial, ternary and superlative relations the negative log-likelihood of the relation,
so that L(e) = p ** (1 / sigma_e). The paper's 1 - p saturates: every pair that is clearly
false gets the same distance 1, and far-off pairs tie instead of ranking.
"""

from __future__ import annotations

import functools
import logging
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from scipy.spatial import cKDTree
from scipy.special import log_expit

from ovsg.encoders.base import TextEncoder
from ovsg.graph.polarity import adjust_predicate_distances
from ovsg.graph.predicates import canonical_predicate
from ovsg.graph.scene_graph import Node, SceneGraph
from ovsg.graph.types import relation_type
from ovsg.grounding.attributes import SAME_ATTRIBUTE, attribute_distances, read_attributes
from ovsg.grounding.config import GroundingConfig
from ovsg.grounding.instance_features import instance_distances, instance_text
from ovsg.grounding.reading import read_query
from ovsg.grounding.scene_names import SceneNames, kind_key
from ovsg.query.dsl import format_edge
from ovsg.query.graph import Branch, Neighbour, QueryGraph, QueryNode, Viewpoint
from ovsg.quoting import excerpt
from ovsg.scorers import SCORERS, EdgePairs, MatchTable, ScoredCandidates
from ovsg.scorers.graph_scorers import context_likelihood, likelihood
from ovsg.scorers.match_table import negated_pairs
from ovsg.spatial.frames import WORLD_LOOK, look_for_anchor, look_for_anchor_or_viewer, to_frame
from ovsg.spatial.keywords import UnknownPhraseError
from ovsg.spatial.parts import part_distance, part_word, phrase_part
from ovsg.spatial.rules import between_fraction
from ovsg.spatial.scorer import SpatialScorer, is_comparative, pragmatic_log_prior
from ovsg.spatial.superlatives import goodness, measured_part, read_superlative

log = logging.getLogger(__name__)

#: A target name farther than this (1 - cosine) from every scene node is reported as unmatched.
WEAK_MATCH_DISTANCE = 0.5
#: A best match farther than this is weak when name and label each hold a word the other lacks (``weak_match``).
KIND_MISMATCH_DISTANCE = 0.4
#: Two single words match within this distance ("mug" and "cup" do; "drop" and "kitchen" do not).
WORD_MATCH_DISTANCE = 0.5
#: Scores within this relative difference tie (identical objects score alike to the last bits, not always exactly).
TIE_TOLERANCE = 1e-9
#: "between": nearest anchors of each name paired per candidate (BETWEEN_K**2 triples at most).
BETWEEN_K = 8
#: "between" holds when more than this share of the target's footprint lies between the anchors ...
BETWEEN_MIN_SHARE = 0.5
#: ... judged this softly.
BETWEEN_TEMPERATURE = 0.1
#: A viewer's position and what they face closer than this (metres) give no direction.
VIEWER_MIN_DISTANCE = 0.05
#: Things whose mean lies within this share of their spread from the room's middle surround it (``_look_at``).
#: On the development sets 0.3 / 0.5 / 0.8 (first tried with a viewer at the doors for these only): ScanRefer
#: 69.9 / 69.8 / 69.6, Nr3D 71.68 / 71.68 / 71.57.
AMID_SHARE = 0.3
#: Scene nodes within this name distance of the best match are the kind a query node names ("the sinks").
SAME_KIND_DISTANCE = 0.05
#: Superlatives compare every candidate with each anchor; anchors beyond this many best name matches are ignored.
MAX_SUPERLATIVE_ANCHORS = 64


#: A relation to a part of a whole ("in the corner of the room") is judged on this share of the
#: whole's footprint diagonal ...
PART_SCALE_SHARE = 0.15
#: ... and never on less than this many metres.
PART_MIN_SCALE = 0.2
#: The least score a subtree gets, so that an anchor whose own relations all fail still ranks by the rest.
CONTEXT_FLOOR = 1e-3
#: A rank counts the candidates whose name and other relations score at least this share of the best's.
FITTING_SHARE = 0.05


class GroundingError(ValueError):
    """A query that cannot be grounded in this scene (e.g. no node of the target's type)."""


@dataclass(frozen=True)
class _TreeWalk:
    """What every level of a query tree's grounding shares: the relations hanging from each query
    node (by key), the viewpoint and its look direction, and the list of relations left out."""

    hanging: dict[tuple, list[Branch]]
    viewpoint: Viewpoint | None
    look: np.ndarray | None
    ignored: list[str]


@dataclass(frozen=True)
class GroundingResult:
    node: Node
    score: float
    explanation: dict[str, Any] = field(default_factory=dict)
    #: How many other candidates have the same score: their order is the scene's node order, not evidence.
    tied: int = 0

    def to_dict(self) -> dict[str, Any]:
        return {
            "id": self.node.id,
            "type": self.node.type,
            "label": self.node.text,
            "score": self.score,
            "tied": self.tied,
            "box": {"min": self.node.box[:3].round(4).tolist(), "max": self.node.box[3:].round(4).tolist()},
            "explanation": self.explanation,
        }


class Grounder:
    """Grounds query graphs in one scene graph with one configuration."""

    def __init__(
        self,
        graph: SceneGraph,
        config: GroundingConfig | None = None,
        spatial_scorer: SpatialScorer | None = None,
    ) -> None:
        self.graph = graph
        self.config = config or GroundingConfig()
        self.scorer = SCORERS.get(self.config.method)
        self.spatial = spatial_scorer or self.config.create_spatial_scorer()
        self.names = SceneNames(graph)
        self._read_by_feature = _read_by_feature(graph)  # (N,) whose names CLIP reads against an instance feature
        self._names_read: dict[QueryNode, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}

    @functools.cached_property
    def _room_xy(self) -> np.ndarray:
        """Where a speaker without a stated viewpoint stands in the "room" frame: amid the objects."""
        graph = self.graph
        objects = graph.of_type("object") if "object" in graph.types else np.arange(len(graph.nodes))
        return np.median(graph.centers[objects, :2], axis=0) if len(objects) else np.zeros(2)

    # ----------------------------------------------------------------- public
    def ground(self, query: QueryGraph | str, top_k: int | None = None) -> list[GroundingResult]:
        """Ranked scene nodes for a query (a ``QueryGraph``, English, or DSL with a ``target @`` line), best first."""
        graph = read_query(query, self.graph)
        table = self.match_table(graph)
        scored, order = self.rank(table)
        k = top_k or self.config.top_k
        return with_ties([self._result(graph, table, scored, int(i)) for i in order[:k]], scored.scores)

    def rank(self, table: MatchTable) -> tuple[ScoredCandidates, np.ndarray]:
        """Score a match table; the order of its candidates, best first (score, then name match, then index).

        Shapes: returns scores (C,) inside ``ScoredCandidates`` and order (C,) positions into the candidates.
        """
        scored = self.scorer(table, self.config.scoring)
        return scored, np.lexsort((table.candidates, table.target_dist, -scored.scores))

    def match_table(self, query: QueryGraph) -> MatchTable:
        """Candidates of the query's target and the pairs of every relation of the target (see ``MatchTable``).

        A query tree is grounded from its leaves up: an anchor with relations of its own is scored
        by them (``_with_context``), so "the mug left of Anna's laptop" pairs each mug with
        laptops weighted by how much each is Anna's. With the ``trees`` part ablated, the query is
        reduced to its star around the target (the paper's matching).
        """
        self._names_read.clear()
        candidates, target_dist = self._candidates(query)
        tree = query.tree() if self.config.uses("trees") else query.star().tree()
        hanging: dict[tuple, list[Branch]] = {}
        for branch in tree:
            hanging.setdefault(branch.parent.key, []).append(branch)
        view = query.viewpoint if self.config.uses("viewpoints") else None
        ignored: list[str] = []
        walk = _TreeWalk(hanging, view, self._viewer_look(view), ignored)
        edges = self._relations(query.target, candidates, walk, target_dist)
        return MatchTable(candidates, target_dist, edges, ignored, self.config.match_table_settings())

    def _relations(
        self, parent: QueryNode, nodes: np.ndarray, walk: _TreeWalk, node_dist: np.ndarray | None = None
    ) -> list[EdgePairs]:
        """The pairs of each relation hanging from a query node, for the scene nodes that may play it.

        Ranks come last and rank only the nodes that fit the rest (``_fitting``): "the chair at the
        table, third from the left" counts chairs at the table, not every chair of the room.
        ``node_dist``: the nodes' own name distances, where they have them (the target's candidates).
        """
        branches = walk.hanging.get(parent.key, [])
        is_rank = [relation_type(b.edge.type).encoder == "rank" for b in branches]
        found: list[EdgePairs | None] = [
            None if rank else self._branch_pairs(b, nodes, walk, None) for b, rank in zip(branches, is_rank)
        ]
        fitting = None
        read = [pairs for pairs in found if pairs is not None]
        if any(is_rank) and read and self.config.uses("ranks_among_fitting"):
            fitting = self._fitting(nodes, read, node_dist)
        for i, branch in enumerate(branches):
            if is_rank[i]:
                found[i] = self._branch_pairs(branch, nodes, walk, fitting)
        return [pairs for pairs in found if pairs is not None]

    def _fitting(self, nodes: np.ndarray, edges: list[EdgePairs], node_dist: np.ndarray | None) -> np.ndarray:
        """Which nodes fit their name and non-rank relations nearly as well as the best one does. Shapes: (C,) bool."""
        dist = np.zeros(len(nodes)) if node_dist is None else node_dist
        table = MatchTable(nodes, dist, edges)
        score = np.exp(-dist / self.config.scoring.sigma_v) * context_likelihood(
            table, self.config.scoring, self.config.tree_reduction
        )
        return score >= FITTING_SHARE * score.max()

    def _branch_pairs(
        self, branch: Branch, nodes: np.ndarray, walk: _TreeWalk, fitting: np.ndarray | None
    ) -> EdgePairs | None:
        """The pairs of one relation, or None with the reason it is left out in ``walk.ignored``."""
        edge = branch.edge
        if edge.negated and not self.config.uses("negation"):
            walk.ignored.append(f"{format_edge(edge)}: negation is ablated")
            return None
        part = self._part_relation(branch, walk)
        absent = [child.name for child in branch.children if not self._in_scene(child)]
        # an anchor's relation to something the scene lacks says nothing about the anchor
        if branch.depth > 1 and absent and part is None:
            walk.ignored.append(f"{format_edge(edge)}: nothing in the scene resembles {absent[0]!r}")
            return None
        neighbour = Neighbour(branch.children, edge, branch.parent_is_subject)
        view = walk.viewpoint
        faced = view is not None and view.position is None and view.facing in neighbour.nodes
        try:
            if part is not None and part[1] is branch.children[0]:  # the whole is the relation's own entity
                found = self._with_context(self._part_pairs(neighbour, nodes, *part), walk)
            elif part is not None:
                found = self._part_pairs(neighbour, nodes, *part)
            else:
                found = self._with_context(self._edge_pairs(neighbour, nodes, walk.look, faced, fitting), walk)
        except UnknownPhraseError as err:  # one unreadable relation should not sink the whole query
            log.warning("ignoring the relation %r: %s", format_edge(edge), err)
            walk.ignored.append(f"{format_edge(edge)}: {err}")
            return None
        if edge.negated:
            found = negated_pairs(found, len(nodes), self.config.scoring.sigma_v)
        return found

    def _part_relation(self, branch: Branch, walk: _TreeWalk) -> tuple[str, QueryNode | None] | None:
        """(part, whole) when a relation places its parent at a part of something ("in the corner of the room").

        Either the phrase ends in a part ("at the end of", ``ovsg.spatial.parts.phrase_part``) and the
        whole is the relation's entity; or the entity is named by a part word that no scene node
        resembles ("corner -- in -- room") and the whole is what the part's own relation names, else
        None (the room the parent is in). On the development sets at cce77aa, reading the phrases'
        parts so (before, the spatial scorer read "at the end of" as "near"): Nr3D 68.86 -> 70.27,
        ScanRefer 64.9 -> 65.3, 15 and 6 sentences gained, 0 and 1 lost.
        """
        if not self.config.uses("entity_parts") or branch.edge.type != "spatial" or len(branch.children) != 1:
            return None
        child = branch.children[0]
        said = phrase_part(branch.edge.phrase)
        if said is not None and branch.parent_is_subject:
            return said, child  # "at the end of the table", "in the corner of the room": that part of it
        part = part_word(child.name)
        if not branch.parent_is_subject or part is None or self._in_scene(child):
            return None
        if any(word in branch.edge.phrase.split() for word in ("far", "away", "farther", "further")):
            return None
        wholes = [b.children[0] for b in walk.hanging.get(child.key, []) if len(b.children) == 1]
        return part, (wholes[0] if wholes else None)

    def _part_pairs(self, neighbour: Neighbour, nodes: np.ndarray, part: str, whole: QueryNode | None) -> EdgePairs:
        """Each node with the wholes near it, scored by how close it is to the whole's ``part``.

        The edge distance is the distance in metres over ``PART_SCALE_SHARE`` of the whole's
        footprint diagonal (at least ``PART_MIN_SCALE``), so a corner of a room is judged on a
        room's scale and a corner of a desk on a desk's.
        """
        if whole is not None:
            pool, pool_dist = self._anchor_pool(whole)
        else:
            pool = self.graph.of_type("region")
            pool_dist = np.zeros(len(pool))
        if len(pool) == 0:
            raise UnknownPhraseError(f"nothing in the scene to find the {part} of")
        owner, pos = self._nearest(nodes, pool, self.config.neighbour_k)
        other = pool[pos]
        boxes = self.graph.boxes
        metres = part_distance(part, boxes[nodes[owner]], boxes[other])
        diagonal = np.linalg.norm(boxes[other, 3:5] - boxes[other, :2], axis=1)
        edge_dist = metres / np.maximum(PART_MIN_SCALE, PART_SCALE_SHARE * diagonal)
        return EdgePairs(neighbour, "pose", owner, other, pool_dist[pos], edge_dist, np.full(len(owner), -1))

    def _with_context(self, pairs: EdgePairs, walk: _TreeWalk) -> EdgePairs:
        """Fold the relations of the pairs' other entities into their node distances.

        Each entity with relations of its own is grounded as a subtree whose candidates are the
        scene nodes that play it in these pairs; its score s (``context_likelihood``) enters as
        ``-sigma_v * log s``, so that every graph scorer, and the GNN's features, read an anchor's
        node likelihood as name match times context.
        """
        played = [pairs.scene_node, pairs.scene_node2]
        contexts: list[MatchTable | None] = []
        for child, scene in zip(pairs.neighbour.nodes, played):
            if child.key not in walk.hanging or scene is None or len(scene) == 0:
                contexts.append(None)
                continue
            nodes = np.unique(scene)
            table = MatchTable(nodes, np.zeros(len(nodes)), self._relations(child, nodes, walk))
            score = context_likelihood(table, self.config.scoring, self.config.tree_reduction)
            extra = -self.config.scoring.sigma_v * np.log(np.clip(score, CONTEXT_FLOOR, 1.0))
            pairs.node_dist = pairs.node_dist + extra[np.searchsorted(nodes, scene)]
            contexts.append(table)
        if any(table is not None for table in contexts):
            pairs.contexts = tuple(contexts)
        return pairs

    # ----------------------------------------------------------------- stage 1
    def _name_distances(self, node: QueryNode) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``_read_names`` of a query node, read once per query: one query asks for the same node's names
        several times (candidates, pools, presence checks). Entries stay valid for the grounder's life (its
        scene and config do not change); ``match_table`` starts afresh so memory stays one query's.
        """
        if node not in self._names_read:
            self._names_read[node] = self._read_names(node)
        return self._names_read[node]

    def _read_names(self, node: QueryNode) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Scene nodes of a query node's type, their name distance, and the node distance a table records.

        The name distance is 1 - dot with the node's label feature, read with the attribute words no
        table scores (with all of them when attributes are ablated; with its colour words for a node
        whose colour no table scores), or, for a node with an instance feature, CLIP's reading of the
        name against it (``instance_features``). With ``scene_names`` a label of the name's own kind
        is distance 0 (the kind of the name with its unscored words, else of the name alone: "the clean
        standard toilet" is a toilet) and the recorded distance is the name read against the scene's labels
        (``SceneNames.relative``), each label read also as its ScanNet category group ("a bin": a trash can,
        ``SceneNames.label_distances``); without it the two are the same. Each distinct label is compared
        once and gathered per node. A name that says no kind ("the object", "the thing"; with
        ``scene_names``) is as near every object but walls, floors and ceilings: ScanNet's label
        "object" is no better a fit.
        Shapes: (N_t,), (N_t,), (N_t,).
        """
        nodes = self.graph.of_type(node.type)
        if len(nodes) == 0:
            return nodes, np.zeros(0), np.zeros(0)
        encoder, labels = self.graph.encoders.for_node_type(node.type), self.graph.labels(node.type)
        if node.type == "object" and node.name in _KINDLESS_NAMES and self.config.uses("scene_names"):
            # "the object on the wall": any kind of thing, but not the room's shell (read once per label)
            shell = np.array([text.split()[-1].lower() in _ROOM_SHELL for text in labels.texts], dtype=float)
            return nodes, shell[labels.of_node], shell[labels.of_node]
        reading = read_attributes(node.attributes) if self.config.uses("attributes") else None
        kept = replace(node, attributes=reading.kept).described if reading else node.described
        reads_kept = np.ones(len(nodes), dtype=bool)
        if reading and reading.colour_words:
            reads_kept = np.all(np.isfinite(self._table_colours(nodes)), axis=1)
        dist, same = np.empty(len(nodes)), np.zeros(len(nodes), dtype=bool)
        for text, rows in ((kept, reads_kept), (node.described, ~reads_kept)):
            if rows.any():
                query = encoder.encode_one(text)
                if self.config.uses("scene_names"):
                    per_label = self.names.label_distances(node.type, query)
                else:
                    per_label = 1.0 - labels.features @ query
                dist[rows] = per_label[labels.of_node[rows]]
                same[rows] = self.names.same_kind(text, node.type)[rows]
        if reading and not same.any():  # "the clean standard toilet" is still a toilet
            same = self.names.same_kind(node.name, node.type)
        instance = self.graph.instance_features(node.type)
        if instance is not None:
            text = instance_text(node, reading)
            feature_encoder = self.graph.encoders.for_instance_features()
            dist[instance.rows] = instance_distances(instance, feature_encoder.encode_one(text))
            same[instance.rows] = self.names.same_kind(text, node.type)[instance.rows]
        if not self.config.uses("scene_names"):
            return nodes, dist, dist
        dist[same] = 0.0
        return nodes, dist, self.names.relative(node.type, dist)

    def _table_colours(self, peers: np.ndarray) -> np.ndarray:
        """The colours the colour table scores: NaN for nodes whose instance feature reads their colour words.

        Shapes: peers (M,) -> (M, 3) sRGB 0-255.
        """
        colours = self.graph.colors[peers].copy()
        colours[self._read_by_feature[peers]] = np.nan
        return colours

    def _attribute_terms(self, node: QueryNode, peers: np.ndarray) -> np.ndarray:
        """The attribute term of each peer, scene nodes matching the node's name (``attribute_distances``).

        Shapes: peers (M,) -> (M,).
        """
        if not node.attributes or not self.config.uses("attributes"):
            return np.zeros(len(peers))
        reading = read_attributes(node.attributes)
        return attribute_distances(reading, self.graph.boxes[peers], self._table_colours(peers))

    def _candidates(self, query: QueryGraph) -> tuple[np.ndarray, np.ndarray]:
        nodes, dist, score = self._name_distances(query.target)
        if len(nodes) == 0:
            raise GroundingError(
                f"scene {self.graph.name!r} has no {query.target.type} nodes, so the target "
                f"{query.target.name!r} cannot be grounded (it has: {', '.join(self.graph.types)})"
            )
        best_index = nodes[int(dist.argmin())]
        best = self.graph.nodes[best_index]
        encoder = self.graph.encoders.for_node_type(query.target.type)
        labels = self.graph.labels(best.type).features
        by_feature = bool(self._read_by_feature[best_index])
        weak = weak_match(query.target.name, best.text, float(dist.min()), encoder, labels, read_words=not by_feature)
        if weak:
            log.warning(
                "no %s in scene %s matches %s well (closest: %s at distance %.2f; %s); the results are guesses",
                query.target.type,
                excerpt(self.graph.name),
                excerpt(query.target.name),
                excerpt(best.text),
                float(dist.min()),
                weak,
            )
        keep = np.flatnonzero(dist <= dist.min() + self.config.candidate_margin)
        keep = keep[np.argsort(dist[keep], kind="stable")[: self.config.max_candidates]]
        return nodes[keep], score[keep] + self._attribute_terms(query.target, nodes[keep])

    # ----------------------------------------------------------------- stage 2
    def _edge_pairs(
        self,
        neighbour: Neighbour,
        candidates: np.ndarray,
        look: np.ndarray | None,
        faced: bool = False,
        fitting: np.ndarray | None = None,
    ) -> EdgePairs:
        """``look``: the viewer's look direction (2,) when the query names a viewpoint, else None;
        ``faced``: the viewpoint faces this relation's anchor ("facing the sofa, the lamp left of it");
        ``fitting``: (C,) the candidates a rank counts among (all when None)."""
        role = relation_type(neighbour.edge.type).encoder
        if role == "words":
            return self._stated_pairs(neighbour, candidates)
        if role == "rank":
            return self._superlative_pairs(neighbour, candidates, look, fitting)
        if len(neighbour.nodes) == 2:
            return self._between_pairs(neighbour, candidates)
        return self._pose_pairs(neighbour, candidates, look, faced)

    # ----------------------------------------------------------------- viewpoint
    def _viewer_look(self, viewpoint: Viewpoint | None) -> np.ndarray | None:
        """The look direction (2,) of the query's viewer, from the entities the viewpoint names.

        The viewer looks from where they stand (the named position, else the middle of the scene)
        to what they face (the named entity, else the middle of the scene). A named kind with
        several members ("facing the sinks") is placed at their mean. None when the two places
        coincide or a named entity is not in the scene (the configured frame applies, with a
        warning). "Facing the bed" is not read as standing before the bed's ScanNet front: on the
        Nr3D development set that reading got 10 of the 15 such sentences right, the look from the
        middle 12 (Nr3D 72.22 -> 72.43, 3 gained, 1 lost; ScanRefer unchanged).
        """
        if viewpoint is None:
            return None
        named = {role: node for role, node in (("position", viewpoint.position), ("facing", viewpoint.facing)) if node}
        members = {role: self._members(node) for role, node in named.items()}
        missing = [named[role].name for role, found in members.items() if len(found) == 0]
        if missing:
            log.warning(
                "the viewpoint names %s, not in this scene: left/right are read in the %s frame",
                " and ".join(map(repr, missing)),
                self.config.frame,
            )
            return None
        middle = self.graph.centers[:, :2].mean(axis=0)
        place = {role: self.graph.centers[found, :2].mean(axis=0) for role, found in members.items()}
        return _direction(place.get("position", middle), place.get("facing", middle))

    def _look_at(self, nodes: np.ndarray) -> np.ndarray | None:
        """Where a speaker who names no viewpoint looks when ranking things ("the chair on the far left",
        "the right wall"): from the room's door(s) at the things compared, or at the room's middle when
        the things surround it (walls, the chairs round a room: their mean is within ``AMID_SHARE`` of
        their spread from the middle). Without a door, or when the things compared are the doors, from
        the middle at them. None (world axes) when the two places coincide.

        Shapes: nodes (M,) -> (2,) unit. On the development sets at 4ac2fcd, from the middle against
        world axes: Nr3D 66.49 -> 67.57, ScanRefer 63.1 -> 64.4. Standing at the door, and reading
        things round the middle from there (before, from the middle towards their mean, an arbitrary
        direction for the walls of a room): Nr3D 71.57 -> 71.78, ScanRefer 69.4 -> 69.8.
        """
        xy = self.graph.centers[nodes, :2]
        middle = xy.mean(axis=0)
        spread = float(np.sqrt(((xy - middle) ** 2).sum(axis=1).mean()))
        if np.linalg.norm(middle - self._room_xy) < AMID_SHARE * spread:
            middle = self._room_xy
        doors = self._door_xy
        from_door = _direction(doors.mean(axis=0), middle) if len(doors) else None
        return from_door if from_door is not None else _direction(self._room_xy, middle)

    @functools.cached_property
    def _door_xy(self) -> np.ndarray:
        """Where the room's doors stand (labels whose last word is a door: "door", "closet doors"). Shapes: (K, 2).

        The scene is read as one room, as a ScanNet scan is; in a building of many rooms the doors' mean
        is nobody's entrance, and the look is as arbitrary as the middle's was.
        """
        labels = self.graph.labels("object")  # read once per distinct label, as a building has 100,000 objects
        is_door = np.array([kind_key((text.split() or [""])[-1]) == "door" for text in labels.texts], dtype=bool)
        return self.graph.centers[self.graph.of_type("object")[is_door[labels.of_node]], :2]

    def _in_scene(self, node: QueryNode) -> bool:
        """Whether some scene node resembles a query node's name (within ``WEAK_MATCH_DISTANCE``)."""
        _, dist, _ = self._name_distances(node)
        return len(dist) > 0 and float(dist.min()) <= WEAK_MATCH_DISTANCE

    def _members(self, node: QueryNode) -> np.ndarray:
        """Scene nodes that match a query node's name as well as the best one does (its kind), and its attributes."""
        nodes, dist, _ = self._name_distances(node)
        if len(nodes) == 0 or dist.min() > WEAK_MATCH_DISTANCE:
            return nodes[:0]
        kind = nodes[dist <= dist.min() + SAME_KIND_DISTANCE]
        return kind[self._attribute_terms(node, kind) <= SAME_ATTRIBUTE]

    def _anchor_pool(self, node: QueryNode) -> tuple[np.ndarray, np.ndarray]:
        """Scene nodes that may play a query node: those within ``anchor_margin`` of its best name match."""
        pool, dist, score = self._name_distances(node)
        close = dist <= dist.min() + self.config.anchor_margin if len(pool) else np.zeros(0, dtype=bool)
        return pool[close], score[close] + self._attribute_terms(node, pool[close])

    def _pose_pairs(
        self, neighbour: Neighbour, candidates: np.ndarray, look: np.ndarray | None, faced: bool
    ) -> EdgePairs:
        """Binary spatial relation: each candidate with its nearest anchors, scored by the spatial scorer."""
        self.spatial.check_phrase(neighbour.edge.phrase)
        pool, pool_dist = self._anchor_pool(neighbour.node)
        owner, pos = self._nearest(candidates, pool, self.config.neighbour_k)
        other = pool[pos]
        cand = candidates[owner]
        subject, anchor = (cand, other) if neighbour.target_is_subject else (other, cand)
        edge_dist = -self._spatial_log_likelihood(neighbour.edge.phrase, subject, anchor, look, faced)
        # "the curtain" presupposes one curtain: compare candidates only against a uniquely named anchor
        unique_anchor = len(pool) > 0 and int(np.sum(pool_dist <= pool_dist.min() + 1e-6)) == 1
        if self.config.relative_relations and unique_anchor and is_comparative(neighbour.edge.phrase):
            best = np.full(len(pool), np.inf)
            np.minimum.at(best, pos, edge_dist)  # the best candidate for each reference entity
            edge_dist = edge_dist - best[pos]
        return EdgePairs(neighbour, "pose", owner, other, pool_dist[pos], edge_dist, np.full(len(owner), -1))

    def _between_pairs(self, neighbour: Neighbour, candidates: np.ndarray) -> EdgePairs:
        """Ternary "between": each candidate with pairs of its nearest anchors of both names."""
        first, first_dist = self._anchor_pool(neighbour.nodes[0])
        second, second_dist = self._anchor_pool(neighbour.nodes[1])
        k = max(1, min(self.config.neighbour_k, BETWEEN_K))
        owner1, pos1 = self._nearest(candidates, first, k)
        owner2, pos2 = self._nearest(candidates, second, k)
        # every first anchor of a candidate with every second anchor of the same candidate
        same = owner1[:, None] == owner2[None, :]
        i1, i2 = np.nonzero(same)
        owner = owner1[i1]
        a1, a2 = first[pos1[i1]], second[pos2[i2]]
        keep = a1 != a2
        owner, a1, a2 = owner[keep], a1[keep], a2[keep]
        node_dist = first_dist[pos1[i1]][keep] + second_dist[pos2[i2]][keep]
        boxes = self.graph.boxes
        inside = between_fraction(boxes[candidates[owner]], boxes[a1], boxes[a2])
        edge_dist = -log_expit((inside - BETWEEN_MIN_SHARE) / BETWEEN_TEMPERATURE)
        return EdgePairs(neighbour, "between", owner, a1, node_dist, edge_dist, np.full(len(owner), -1), a2)

    def _superlative_pairs(
        self, neighbour: Neighbour, candidates: np.ndarray, look: np.ndarray | None, fitting: np.ndarray | None
    ) -> EdgePairs:
        """Superlatives rank the candidates against each other (per anchor when there is one): the wanted
        measure is the rank-th best among the ``fitting`` candidates, and every candidate is scored by how
        far its own measure is from it."""
        sup = read_superlative(neighbour.edge.phrase)
        boxes = self.graph.boxes
        c = len(candidates)
        if fitting is None:
            fitting = np.ones(c, dtype=bool)
        if not sup.anchored:
            if neighbour.nodes:
                raise GroundingError(f"the superlative {neighbour.edge.phrase!r} takes no reference entity")
            if look is None and self.config.frame != "world" and sup.measure != "middle":
                look = self._look_at(candidates[fitting])
            if sup.measure == "middle" and look is None and fitting.sum() < 3:
                # two have no middle one: "the ottoman in the middle" is the one nearer the room's middle
                good = -np.linalg.norm(self.graph.centers[candidates, :2] - self._room_xy, axis=1)
            else:
                good = goodness(sup, boxes[candidates], look=look)
            # rank r ("second from the left"): the r-th best measure is the one to match
            counted = good[fitting]
            wanted = _ranked_best(counted, np.zeros(len(counted), dtype=np.int64), 1, neighbour.edge.rank)[0]
            edge_dist = np.abs(wanted - good) / sup.scale
            return EdgePairs(neighbour, "rank", np.arange(c), candidates, np.zeros(c), edge_dist, np.full(c, -1))
        if not neighbour.nodes:
            raise GroundingError(f"the superlative {neighbour.edge.phrase!r} needs a reference entity")
        pool, pool_dist = self._anchor_pool(neighbour.node)
        pool, pool_dist = pool[:MAX_SUPERLATIVE_ANCHORS], pool_dist[:MAX_SUPERLATIVE_ANCHORS]
        owner = np.repeat(np.arange(c), len(pool))
        pos = np.tile(np.arange(len(pool)), c)
        other = pool[pos]
        keep = other != candidates[owner]
        owner, pos, other = owner[keep], pos[keep], other[keep]
        part = measured_part(neighbour.edge.phrase)[1] if self.config.uses("entity_parts") else None
        good = goodness(sup, boxes[candidates[owner]], boxes[other], part=part)
        counted = fitting[owner]
        wanted = _ranked_best(good[counted], pos[counted], len(pool), neighbour.edge.rank)
        edge_dist = np.abs(wanted[pos] - good) / sup.scale
        return EdgePairs(neighbour, "rank", owner, other, pool_dist[pos], edge_dist, np.full(len(owner), -1))

    def _nearest(self, candidates: np.ndarray, pool: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Each candidate with its nearest ``k`` pool nodes, itself excluded (all when the pool is small).

        Shapes:
            candidates: (C,), pool: (Q,) -> owner: (P,) positions into candidates, pos: (P,) positions into pool.
        """
        if len(pool) == 0:
            empty = np.zeros(0, dtype=np.int64)
            return empty, empty
        if len(pool) <= k + 1:
            owner = np.repeat(np.arange(len(candidates)), len(pool))
            pos = np.tile(np.arange(len(pool)), len(candidates))
        else:
            centers = self.graph.centers
            _, nearest = cKDTree(centers[pool]).query(
                centers[candidates], k=k + 1
            )  # +1: a candidate may be in the pool
            owner = np.repeat(np.arange(len(candidates)), k + 1)
            pos = nearest.reshape(-1)
        keep = pool[pos] != candidates[owner]
        return owner[keep], pos[keep]

    def _spatial_log_likelihood(
        self, phrase: str, subject: np.ndarray, anchor: np.ndarray, look: np.ndarray | None = None, faced: bool = False
    ) -> np.ndarray:
        """Log-likelihood that ``phrase`` describes each (subject, anchor) pose pair.

        In the viewer's frame when ``look`` is given (the query names a viewpoint), else in the
        configured frame. A viewer facing the anchor itself stands before each anchor's own
        front where it is known (so "facing the sofa" means the sofa that is the anchor).
        """
        if len(subject) == 0:
            return np.zeros(0)
        if look is not None:
            look = np.broadcast_to(look, (len(anchor), 2))
            if faced:
                own = look_for_anchor(self.graph.facing[anchor])
                look = np.where(np.all(np.isfinite(self.graph.facing[anchor]), axis=1)[:, None], own, look)
        elif self.config.frame == "anchor":
            look = look_for_anchor(self.graph.facing[anchor])
        elif self.config.frame == "room":
            centres = self.graph.centers[anchor, :2]
            look = look_for_anchor_or_viewer(self.graph.facing[anchor], self._room_xy, centres)
        else:
            look = np.broadcast_to(WORLD_LOOK, (len(anchor), 2))
        origin = self.graph.centers[anchor, :2]
        boxes, facing = self.graph.boxes, self.graph.facing
        framed_subject = to_frame(boxes[subject], look, origin, facing[subject])
        framed_anchor = to_frame(boxes[anchor], look, origin, facing[anchor])
        log_p = self.spatial.log_score(phrase, framed_subject, framed_anchor)
        if not self.spatial.pragmatic:  # a scorer that only says whether the phrase holds
            log_p = log_p + pragmatic_log_prior(phrase, framed_subject, framed_anchor)
        return log_p

    def _stated_pairs(self, neighbour: Neighbour, candidates: np.ndarray) -> EdgePairs:
        """Pairs joined by a stated relation of the edge's type, in the edge's direction."""
        table = self.graph.relations.get(neighbour.edge.type)
        empty = np.zeros(0, dtype=np.int64)
        if table is None:
            return EdgePairs(neighbour, "stated", empty, empty, np.zeros(0), np.zeros(0), empty)
        position = np.full(len(self.graph), -1, dtype=np.int64)
        position[candidates] = np.arange(len(candidates))
        if neighbour.target_is_subject:
            own_end, other_end = table.subject, table.object
        else:
            own_end, other_end = table.object, table.subject
        rows = np.flatnonzero(position[own_end] >= 0)
        pool, _, pool_dist = self._name_distances(neighbour.node)
        node_dist_of = np.full(len(self.graph), np.inf)
        node_dist_of[pool] = pool_dist + self._attribute_terms(neighbour.node, pool)
        rows = rows[np.isfinite(node_dist_of[other_end[rows]])]  # the other end must be of the query node's type
        encoder = self.graph.encoders.for_relation_type(neighbour.edge.type)
        q = encoder.encode_one(canonical_predicate(neighbour.edge.phrase))
        edge_dist = 1.0 - table.features[rows] @ q
        if self.config.uses("polarity"):
            edge_dist = adjust_predicate_distances(neighbour.edge.phrase, [table.texts[r] for r in rows], edge_dist)
        other = other_end[rows]
        return EdgePairs(neighbour, "stated", position[own_end[rows]], other, node_dist_of[other], edge_dist, rows)

    # ----------------------------------------------------------------- output
    def _result(self, query: QueryGraph, table: MatchTable, scored: ScoredCandidates, i: int) -> GroundingResult:
        cfg = self.config
        node = self.graph.nodes[table.candidates[i]]
        target_dist = float(table.target_dist[i])
        explanation: dict[str, Any] = {
            "target": {
                "query": f"{query.target.name} {{{query.target.type}}}",
                "node_distance": _rounded(target_dist),
                "node_likelihood": round(float(np.exp(-target_dist / cfg.scoring.sigma_v)), 4),
            },
            "edges": [],
        }
        if table.ignored:
            explanation["ignored"] = list(table.ignored)
        explanation["edges"] = self._edge_entries(table, scored, i)
        return GroundingResult(node=node, score=float(scored.scores[i]), explanation=explanation)

    def _edge_entries(self, table: MatchTable, scored: ScoredCandidates, i: int) -> list[dict[str, Any]]:
        """How each relation of candidate ``i`` was matched; an anchor's own relations nest under ``context``."""
        cfg = self.config
        entries = []
        for edge, best in zip(table.edges, scored.best_pair):
            entry: dict[str, Any] = {"query": format_edge(edge.neighbour.edge)}
            p = int(best[i])
            if edge.neighbour.edge.negated and p >= 0:
                # the likelihood that it holds; "matched" names the entity closest to breaking it, if any
                entry["negated_likelihood"] = round(float(np.exp(-edge.edge_dist[p] / cfg.scoring.sigma_e)), 4)
            if p < 0 or edge.scene_node[p] < 0:
                entry["matched"] = None
                entries.append(entry)
                continue
            nd, ed = float(edge.node_dist[p]), float(edge.edge_dist[p])
            matched = [int(edge.scene_node[p])] + ([int(edge.scene_node2[p])] if edge.scene_node2 is not None else [])
            entry.update(
                matched=_node_ref(self.graph.nodes[matched[0]]),
                relation=self._relation_label(edge, p),
                node_distance=_rounded(nd),
                edge_distance=_rounded(ed),
                node_likelihood=round(float(np.exp(-nd / cfg.scoring.sigma_v)), 4),
                edge_likelihood=round(float(np.exp(-ed / cfg.scoring.sigma_e)), 4),
            )
            if len(matched) == 2:
                entry["matched2"] = _node_ref(self.graph.nodes[matched[1]])
            context = [
                sub_entry
                for sub, scene in zip(edge.contexts, matched)
                if sub is not None
                for sub_entry in self._edge_entries(
                    sub, likelihood(sub, cfg.scoring), int(np.searchsorted(sub.candidates, scene))
                )
            ]
            if context:
                entry["context"] = context
            entries.append(entry)
        return entries

    def _relation_label(self, edge: EdgePairs, p: int) -> str:
        if edge.kind == "stated":
            return self.graph.relations[edge.neighbour.edge.type].texts[int(edge.relation[p])]
        return {"pose": "pose pair", "between": "position between the two", "rank": "rank among candidates"}[edge.kind]


#: Names that say no kind of thing ("the object on the wall"); "furniture" does.
_KINDLESS_NAMES = frozenset({"object", "item", "thing"})
#: What a room is made of, which no "object" in it is.
_ROOM_SHELL = frozenset({"wall", "walls", "floor", "ceiling"})


def weak_match(
    name: str, label: str, distance: float, encoder: TextEncoder, features: np.ndarray, read_words: bool = True
) -> str | None:
    """Why a target name's best match (``label`` at ``distance``) is weak, or None when it is not.

    Three ways: nothing is close (``WEAK_MATCH_DISTANCE``); the name holds words its encoder cannot
    read whole that match no scene node either ("die Tasse": the match rests on the other words); or
    a middling match (``KIND_MISMATCH_DISTANCE``) where name and label each hold a word the other
    lacks, two kinds of one thing ("drop table" and "kitchen table"). Sentence features of phrases
    that share one word sit near 0.5 whatever the other words say, so distance alone misses these.
    The word checks compare the name with labels; ``read_words=False`` skips them for a match that
    CLIP read from an instance feature, where the label is not what matched.

    Shapes:
        features: (U, D) unit rows, the distinct labels of the scene nodes of the target's type.
    """
    if distance > WEAK_MATCH_DISTANCE:
        return "nothing in the scene resembles it"
    if not read_words:
        return None
    words = [w for w in name.split() if w not in ("other", "another")]
    unread = [
        w
        for w in words
        if not encoder.knows_word(w) and float((1.0 - features @ encoder.encode_one(w)).min()) > WEAK_MATCH_DISTANCE
    ]
    if unread:
        return f"the encoder does not know {', '.join(map(excerpt, unread[:3]))} and the scene has nothing like it"
    if distance > KIND_MISMATCH_DISTANCE:
        own, theirs = _unmatched_words(words, label.split(), encoder), _unmatched_words(label.split(), words, encoder)
        if own and theirs:
            return f"{excerpt(own[0])} and {excerpt(theirs[0])} name different kinds"
    return None


def _unmatched_words(words: list[str], others: list[str], encoder: TextEncoder) -> list[str]:
    """Words with no word of ``others`` within ``WORD_MATCH_DISTANCE``."""
    if not words or not others:
        return list(words)
    close = (1.0 - encoder.encode(words) @ encoder.encode(others).T).min(axis=1) <= WORD_MATCH_DISTANCE  # (W,)
    return [w for w, ok in zip(words, close) if not ok]


def _read_by_feature(graph: SceneGraph) -> np.ndarray:
    """Which nodes have an instance feature that an instance encoder reads. Shapes: (N,) bool."""
    read = np.zeros(len(graph), dtype=bool)
    for type_name in graph.types:
        instance = graph.instance_features(type_name)
        if instance is not None:
            read[graph.of_type(type_name)[instance.rows]] = True
    return read


def with_ties(results: list[GroundingResult], scores: np.ndarray) -> list[GroundingResult]:
    """Each result with the number of other candidates whose score equals its own (``tied``).

    Shapes:
        scores: (C,) the scores of every candidate, not only the results returned.
    """
    return [
        replace(r, tied=int(np.sum(np.isclose(scores, r.score, rtol=TIE_TOLERANCE, atol=0.0))) - 1) for r in results
    ]


def _direction(start: np.ndarray, end: np.ndarray) -> np.ndarray | None:
    """The unit direction (2,) from ``start`` to ``end``, or None when they are within ``VIEWER_MIN_DISTANCE``."""
    d = end - start
    norm = float(np.linalg.norm(d))
    return d / norm if norm > VIEWER_MIN_DISTANCE else None


def _ranked_best(good: np.ndarray, group: np.ndarray, groups: int, rank: int) -> np.ndarray:
    """The ``rank``-th best goodness in each group ("the second closest to the door": per door), or -inf
    for an empty group; past the group's size, its worst.

    Shapes: good (P,), group (P,) ints in [0, groups) -> (groups,).
    """
    wanted = np.full(groups, -np.inf)
    if rank == 1:
        np.maximum.at(wanted, group, good)
        return wanted
    for g in np.unique(group):
        ordered = np.sort(good[group == g])[::-1]
        wanted[g] = ordered[min(rank, len(ordered)) - 1]
    return wanted


def _rounded(x: float) -> float:
    """Four decimals, and never a negative zero (1 - dot of identical unit vectors can be -1e-8)."""
    return round(x, 4) + 0.0


def _node_ref(node: Node) -> dict[str, Any]:
    return {"id": node.id, "type": node.type, "label": node.text}
