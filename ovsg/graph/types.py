"""Node and relation types: an open set that new types join by registering.

A type says which encoder role its features come from, so a new node type (say
``robot``) or relation type plugs in without touching the matcher.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from ovsg.registry import Registry

#: Which encoder of an ``EncoderSet`` encodes a node's text.
NodeEncoderRole = Literal["object", "name"]
#: How a relation is compared: by the pose pair (spatial scorer), by its text's word vectors, or by
#: ranking the candidates against each other (superlatives: "closest", "largest").
RelationEncoderRole = Literal["pose", "words", "rank"]


@dataclass(frozen=True)
class NodeType:
    name: str
    encoder: NodeEncoderRole
    description: str


@dataclass(frozen=True)
class RelationType:
    name: str
    encoder: RelationEncoderRole
    description: str


NODE_TYPES: Registry[NodeType] = Registry("node type")
RELATION_TYPES: Registry[RelationType] = Registry("relation type")

#: Alternative spellings accepted in scene files and queries ("{user}" is the paper's word for an agent).
NODE_TYPE_ALIASES = {"user": "agent", "person": "agent", "room": "region"}


def register_node_type(name: str, encoder: NodeEncoderRole, description: str = "") -> NodeType:
    """Add a node type; its nodes are encoded by the ``encoder`` role of the encoder set."""
    node_type = NodeType(name, encoder, description)
    NODE_TYPES.add(name, node_type)
    return node_type


def register_relation_type(name: str, encoder: RelationEncoderRole, description: str = "") -> RelationType:
    relation_type = RelationType(name, encoder, description)
    RELATION_TYPES.add(name, relation_type)
    return relation_type


def node_type(name: str) -> NodeType:
    """Look a node type up by name or alias; ``ValueError`` lists the registered types."""
    key = name.strip().lower()
    return NODE_TYPES.get(NODE_TYPE_ALIASES.get(key, key))


def relation_type(name: str) -> RelationType:
    return RELATION_TYPES.get(name)


register_node_type("object", "object", "a static thing: its feature is an instance feature or its label's text feature")
register_node_type("agent", "name", "a person or robot, known by name")
register_node_type("region", "name", "a place that contains objects: a table top, a room, a building")
register_relation_type("spatial", "pose", "positional; scored from the two nodes' boxes")
register_relation_type("abstract", "words", "ownership, preference, affordance; compared by word vectors")
register_relation_type("superlative", "rank", "compares the candidates with each other: closest, farthest, largest")
