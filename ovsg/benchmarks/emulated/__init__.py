"""The paper's ScanNet protocol, emulated: buildings of real scans, agents, and rule-decided queries.

A building is several ScanNet scans side by side, one region each, with agents on free floor
and abstract relations ("likes", "owns", ...) drawn by a seeded process (``building``).
Queries target an object with same-label distractors in the building; their relations are
*facts* decided by the geometric rules (``ovsg.spatial.rules``), chosen to rule the
distractors out (``facts``); no scorer that is evaluated takes part. Each target gives an
``object-only`` query (1-2 spatial facts) and a ``whole`` one (plus the room and/or an agent
relation); targets that have them also give the kinds of what people add (``added``): a
``chain`` (an ambiguous anchor picked out by its own fact), a ``negation`` ("not next to a
bin") and a ``size`` ("the largest chair", "the large chair"). Each query has its query graph
and two English renderings (``render``, ``queries``):
the standard wording and a vocabulary study with object synonyms and the SRP's held-out
spatial wording. Words and phrasings are data (``vocabulary``, ``ovsg/data/emulated_words.json``).

Everything is drawn from explicit ``numpy.random.Generator`` objects: the same config and
seed give the same buildings and queries, whatever else runs. ``generate(config, rng, scans)``
is the entry point; ``EmulatedConfig(split="train")`` gives training queries for a learned scorer.
"""

from __future__ import annotations

from ovsg.benchmarks.emulated.building import EmulatedBuilding
from ovsg.benchmarks.emulated.config import (
    ADDED_KINDS,
    GENERATOR,
    GENERATOR_VERSION,
    PAPER_KINDS,
    QUERY_KINDS,
    EmulatedConfig,
    QueryKind,
)
from ovsg.benchmarks.emulated.facts import Fact
from ovsg.benchmarks.emulated.generator import generate, manifest
from ovsg.benchmarks.emulated.nouns import concept
from ovsg.benchmarks.emulated.queries import EmulatedQuery

__all__ = [
    "ADDED_KINDS",
    "GENERATOR",
    "GENERATOR_VERSION",
    "PAPER_KINDS",
    "QUERY_KINDS",
    "EmulatedBuilding",
    "EmulatedConfig",
    "EmulatedQuery",
    "Fact",
    "QueryKind",
    "concept",
    "generate",
    "manifest",
]
