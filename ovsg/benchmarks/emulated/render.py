"""English for a target and its facts, and the query graph that says exactly that.

Wording is drawn from the vocabulary's tables (``RENDER_PHRASES`` or the study's wording,
agent forms, commands, region sentences, negation forms, size words); names from the
synonyms in the vocabulary study.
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
    NEGATED_SUPPORT_FORMS,
    NEGATION_FORMS,
    PREDICATES,
    REGION_PHRASES,
    REGION_SENTENCES,
    SIZE_WORDS,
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
    said: dict[str, int] = field(default_factory=dict)  # anchor key -> the mod that names it (for its own facts)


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
    the other relations or in a sentence of its own, several relations joined by "and" or ",";
    an anchor's own fact as a relative clause right after the anchor ("that is next to the
    sofa"); a negation after another relation without "that" ("..., not next to a bin"); a
    size as a superlative or an attribute before the name. Names come from ``synonyms`` where
    a label has any (kept when a synonym would collide with another name of the query); spatial
    wording from ``phrases``. Draws are made in a fixed order (names, then each fact, then
    joins, command and region sentence).
    """
    names = _names(target, facts, nodes, rng, synonyms)
    t_node = QueryNode(names[target.text])
    clauses = _Clauses()
    spoken = t_node.name
    for f in facts:
        if f.kind == "abstract":
            _agent(clauses, f, t_node, nodes, rng)
        elif f.kind == "region":
            _region(clauses, f, t_node, nodes, rng)
        elif f.kind == "size":
            t_node, spoken = _size(clauses, f, t_node, rng)
        elif f.about != target.key:
            _anchor_fact(clauses, f, QueryNode(names[nodes[f.subject].text]), names[nodes[f.object].text], rng, phrases)
        elif f.negated:
            _negated(clauses, f, t_node, names[nodes[f.object].text], rng, phrases)
        else:
            _spatial(clauses, f, t_node, names[nodes[f.object].text], rng, phrases)
    return _sentence(clauses, spoken, rng), QueryGraph(t_node, tuple(clauses.edges))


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
    clauses.said[f.object] = len(clauses.mods)
    clauses.mods.append(f"{lead}{phrase} the {a_name}")
    clauses.edges.append(QueryEdge(t_node, phrase, QueryNode(a_name)))


def _anchor_fact(
    clauses: _Clauses, f: Fact, a_node: QueryNode, b_name: str, rng: np.random.Generator, phrases: Wording
) -> None:
    """An anchor's own fact, as a relative clause right after the anchor: "on the table that is next to the sofa"."""
    phrase = _pick(rng, phrases[f.relations])
    verb = "are" if is_plural(a_node.name) else "is"
    lead = _pick(rng, (f"that {verb} ", f"which {verb} "))
    clauses.mods[clauses.said[f.subject]] += f" {lead}{phrase} the {b_name}"
    clauses.edges.append(QueryEdge(a_node, phrase, QueryNode(b_name)))


def _negated(
    clauses: _Clauses, f: Fact, t_node: QueryNode, a_name: str, rng: np.random.Generator, phrases: Wording
) -> None:
    """ "that is not next to a bin", "without a bag on it": a negated edge with the phrase as positive."""
    plural = is_plural(t_node.name)
    a = f"{'any' if is_plural(a_name) else article(a_name)} {a_name}"
    # after another relation, a relative clause would describe that relation's anchor: "not ..." alone then
    after = bool(clauses.mods)
    if f.relations == SUPPORTS:
        forms = [form for form in NEGATED_SUPPORT_FORMS if not after or form.startswith("with")]
        form = _pick(rng, forms)
        clauses.mods.append(form.format(a=a, do="do" if plural else "does", have="have" if plural else "has"))
        clauses.edges.append(QueryEdge(QueryNode(a_name), "on", t_node, negated=True))
        return
    phrase = _pick(rng, phrases[f.relations])
    forms = [form for form in NEGATION_FORMS if not after or form.startswith("not")]
    clauses.mods.append(_pick(rng, forms).format(be="are" if plural else "is", phrase=phrase, a=a))
    clauses.edges.append(QueryEdge(t_node, phrase, QueryNode(a_name), negated=True))


def _size(clauses: _Clauses, f: Fact, t_node: QueryNode, rng: np.random.Generator) -> tuple[QueryNode, str]:
    """ "the largest chair" (a superlative of the target) or "the large chair" (an attribute of it):
    the target node and the words said for it."""
    form, word = SIZE_WORDS[f.relations[0]][int(rng.integers(len(SIZE_WORDS[f.relations[0]])))]
    if form == "attribute":
        return QueryNode(t_node.name, t_node.type, (word,)), f"{word} {t_node.name}"
    clauses.edges.append(QueryEdge(t_node, word, None, "superlative"))
    return t_node, f"{word} {t_node.name}"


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
