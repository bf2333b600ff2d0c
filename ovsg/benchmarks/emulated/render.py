"""English for a target and its facts, and the query graph that says exactly that.

Wording is drawn from the vocabulary's tables (``RENDER_PHRASES`` or the study's wording,
agent forms, commands, region sentences); names from the synonyms in the vocabulary study.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ovsg.benchmarks.emulated.facts import Fact
from ovsg.benchmarks.emulated.nouns import article, is_plural
from ovsg.benchmarks.emulated.vocabulary import (
    AGENT_FORMS,
    COMMANDS,
    PREDICATES,
    REGION_PHRASES,
    REGION_SENTENCES,
    SUPPORT_FORMS,
    SUPPORTS,
    Wording,
)
from ovsg.graph.scene_graph import Node
from ovsg.query.graph import QueryEdge, QueryGraph, QueryNode


def _pick(rng: np.random.Generator, options: Sequence[str]) -> str:
    return options[int(rng.integers(len(options)))]


@dataclass
class _Clauses:
    """The pieces of one rendering, filled fact by fact, and the query edges they state."""

    prefix: str = ""  # "Nami's favourite": replaces the article
    agent_clause: str = ""  # "that Nami likes", right after the noun
    region: str = ""  # "in the kitchen"
    region_sentence: bool = False  # said as "It is in the kitchen." after the query
    mods: list[str] = field(default_factory=list)  # spatial relations, in fact order
    edges: list[QueryEdge] = field(default_factory=list)


def render(
    facts: Sequence[Fact],
    target: Node,
    nodes: dict[str, Node],
    rng: np.random.Generator,
    phrases: Wording,
    synonyms: dict[str, tuple[str, ...]],
) -> tuple[str, QueryGraph]:
    """English for a target and its facts, and the query graph that says exactly that.

    Clauses are ordered so that each describes the target when read by the offline parser's
    attachment rules: an agent clause right after the noun (then a comma), the room before
    the other relations or in a sentence of its own, several relations joined by "and" or ",".
    Names come from ``synonyms`` where a label has any (kept when a synonym would collide with
    another name of the query); spatial wording from ``phrases``. Draws are made in a fixed
    order (names, then each fact, then joins, command and region sentence).
    """
    names = _names(target, facts, nodes, rng, synonyms)
    t_node = QueryNode(names[target.text])
    clauses = _Clauses()
    for f in facts:
        if f.kind == "abstract":
            _agent(clauses, f, t_node, nodes, rng)
        elif f.kind == "region":
            _region(clauses, f, t_node, nodes, rng)
        else:
            _spatial(clauses, f, t_node, names[nodes[f.object].text], rng, phrases)
    return _sentence(clauses, t_node.name, rng), QueryGraph(t_node, tuple(clauses.edges))


def _names(
    target: Node,
    facts: Sequence[Fact],
    nodes: dict[str, Node],
    rng: np.random.Generator,
    synonyms: dict[str, tuple[str, ...]],
) -> dict[str, str]:
    """The name said for each label of the query: a synonym where there is one that collides with no other name."""
    labels = [target.text] + [nodes[f.object].text for f in facts if f.kind == "spatial"]
    names: dict[str, str] = {}
    for label in labels:
        if label in names:
            continue
        choice = _pick(rng, synonyms[label]) if synonyms.get(label) else label
        names[label] = label if choice in names.values() or choice in labels else choice
    return names


def _agent(clauses: _Clauses, f: Fact, t_node: QueryNode, nodes: dict[str, Node], rng: np.random.Generator) -> None:
    agent = nodes[f.subject].text
    verb = PREDICATES[f.relations[0]]
    form, template = AGENT_FORMS[verb][int(rng.integers(len(AGENT_FORMS[verb])))]
    if form == "prefix":
        clauses.prefix = template.format(agent=agent)
    else:
        clauses.agent_clause = template.format(agent=agent)
    clauses.edges.append(QueryEdge(QueryNode(agent.lower(), "agent"), verb, t_node, "abstract"))


def _region(clauses: _Clauses, f: Fact, t_node: QueryNode, nodes: dict[str, Node], rng: np.random.Generator) -> None:
    room = nodes[f.object].text
    phrase = _pick(rng, REGION_PHRASES)
    clauses.region_sentence = bool(rng.random() < 0.3) and not is_plural(t_node.name)
    clauses.region = f"{phrase} the {room}"
    clauses.edges.append(QueryEdge(t_node, phrase, QueryNode(room, "region")))


def _spatial(
    clauses: _Clauses, f: Fact, t_node: QueryNode, a_name: str, rng: np.random.Generator, phrases: Wording
) -> None:
    if f.relations == SUPPORTS:
        clauses.mods.append(_pick(rng, SUPPORT_FORMS).format(a=f"{article(a_name)} {a_name}", anchor=a_name))
        clauses.edges.append(QueryEdge(QueryNode(a_name), "on", t_node))
        return
    phrase = _pick(rng, phrases[f.relations])
    verb = "are" if is_plural(t_node.name) else "is"
    lead = _pick(rng, ("", "", "", f"that {verb} ", f"which {verb} "))
    clauses.mods.append(f"{lead}{phrase} the {a_name}")
    clauses.edges.append(QueryEdge(t_node, phrase, QueryNode(a_name)))


def _sentence(clauses: _Clauses, t_name: str, rng: np.random.Generator) -> str:
    """The noun phrase with its clauses, asked as a command or question, capitalised."""
    parts = ([clauses.region] if clauses.region and not clauses.region_sentence else []) + clauses.mods
    body = f"{clauses.prefix} {t_name}" if clauses.prefix else t_name
    if clauses.agent_clause:
        body += f" {clauses.agent_clause}"
        if parts:
            body += ","
    for i, part in enumerate(parts):
        body += (f" {part}") if i == 0 else _pick(rng, (" and ", ", ")) + part
    text = _pick(rng, COMMANDS).format(np=body if clauses.prefix else f"the {body}")
    if clauses.region and clauses.region_sentence:
        room_phrase, room = clauses.region.split(" the ", 1)
        text = text.rstrip(".?") + ". " + _pick(rng, REGION_SENTENCES).format(phrase=room_phrase, region=room)
    return text[0].upper() + text[1:]
