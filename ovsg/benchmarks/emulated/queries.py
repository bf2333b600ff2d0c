"""Queries: per target, an object-only and a whole query, each with its graph and two renderings.

``object-only`` queries state 1-2 spatial facts; ``whole`` queries the same facts plus the
target's room and/or one of its agent relations; the added kinds (``chain``, ``negation``,
``size``) what their choosers in ``added`` find. ``unique`` records whether, by the same
rules, no distractor satisfies all of a query's facts. Each query has its query graph
(``graph``), an English rendering (``text``) and a vocabulary-study rendering (``study_text``,
``study_graph``) with object synonyms and the SRP's held-out spatial wording.
"""

from __future__ import annotations

import logging
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from ovsg.benchmarks.emulated.added import CHOOSERS
from ovsg.benchmarks.emulated.building import EmulatedBuilding
from ovsg.benchmarks.emulated.config import ADDED_KINDS, EmulatedConfig, QueryKind
from ovsg.benchmarks.emulated.facts import (
    BuildingFacts,
    Fact,
    choose_context,
    choose_spatial_facts,
    choose_targets,
)
from ovsg.benchmarks.emulated.render import render
from ovsg.benchmarks.emulated.vocabulary import RENDER_PHRASES, SYNONYMS, study_phrases
from ovsg.graph.scene_graph import Node
from ovsg.query.dsl import format_dsl
from ovsg.query.graph import QueryGraph

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class EmulatedQuery:
    """A generated query: the answer, the facts it states, its graph and its two renderings."""

    building: str
    index: int
    kind: QueryKind
    target: str  # node key of the answer in the building
    label: str
    distractors: int  # same-label objects in the building besides the target
    facts: tuple[Fact, ...]
    unique: bool  # no distractor satisfies every fact (by the same rules)
    graph: QueryGraph  # what a perfect parser would make of ``text``
    text: str
    study_graph: QueryGraph  # the same for ``study_text``
    study_text: str

    def to_dict(self) -> dict[str, Any]:
        doc = asdict(self)
        doc["graph"] = format_dsl(self.graph)
        doc["study_graph"] = format_dsl(self.study_graph)
        doc["facts"] = [asdict(f) for f in self.facts]
        return doc


def make_queries(config: EmulatedConfig, rng: np.random.Generator, building: EmulatedBuilding) -> list[EmulatedQuery]:
    """``queries_per_building`` targets, each as an object-only and a whole query, rendered twice; then
    up to ``queries_per_building`` queries of each added kind, from the same targets in the same order.

    Separate child generators draw the facts, the standard rendering and the study rendering,
    so the standard queries do not depend on the study's draws; each added kind has a child of
    its own (spawned after those three), so adding a kind leaves every other kind's draws as they were.
    """
    fact_rng, text_rng, study_rng, *added_rngs = rng.spawn(3 + len(ADDED_KINDS))
    facts = BuildingFacts(building, config)
    study_wording, _ = study_phrases()
    out: list[EmulatedQuery] = []
    targets = choose_targets(config, fact_rng, facts, building.spec.relations)

    def add(kind: str, target: Node, query_facts: list[Fact], rngs: tuple[np.random.Generator, ...]) -> None:
        distractors = facts.distractors(target)
        text, graph = render(query_facts, target, facts.key_to, rngs[0], RENDER_PHRASES, {})
        study_text, study_graph = render(query_facts, target, facts.key_to, rngs[1], study_wording, SYNONYMS)
        out.append(
            EmulatedQuery(
                building=building.name,
                index=len(out),
                kind=kind,  # type: ignore[arg-type]
                target=target.key,
                label=target.text,
                distractors=len(distractors),
                facts=tuple(query_facts),
                unique=not facts.satisfying_all(query_facts, distractors),
                graph=graph,
                text=text,
                study_graph=study_graph,
                study_text=study_text,
            )
        )

    for target in targets:
        if len(out) >= 2 * config.queries_per_building:
            break
        distractors = facts.distractors(target)
        spatial = choose_spatial_facts(config, fact_rng, facts, target, distractors)
        if not spatial:
            continue
        context = choose_context(config, fact_rng, facts, target, distractors)
        if not context:
            continue
        add("object-only", target, spatial, (text_rng, study_rng))
        add("whole", target, [*spatial, *context], (text_rng, study_rng))
    if len(out) < 2 * config.queries_per_building:
        log.info(
            "%s: %d targets with usable facts (asked for %d)", building.name, len(out) // 2, config.queries_per_building
        )
    out = [q for q in out if q.kind in config.kinds]
    for kind, kind_rng in zip(ADDED_KINDS, added_rngs):
        if kind not in config.kinds:
            continue
        choice_rng, *rngs = kind_rng.spawn(3)
        made = 0
        for target in targets:
            if made >= config.queries_per_building:
                break
            query_facts = CHOOSERS[kind](choice_rng, facts, target, facts.distractors(target))
            if query_facts:
                add(kind, target, query_facts, tuple(rngs))
                made += 1
    return out
