"""ovsg: context-aware entity grounding with open-vocabulary 3D scene graphs.

import ovsg
scene = ovsg.load_scene("demo")
results = ovsg.Grounder(scene).ground("target @ cup; zoro {agent} -- likes [abstract] -- cup")
"""

from __future__ import annotations

from pathlib import Path

from ovsg.encoders import ENCODERS, TextEncoder, create_encoder
from ovsg.encoders.encoder_set import EncoderConfig, EncoderSet
from ovsg.graph.scene_graph import Node, Relation, SceneGraph
from ovsg.graph.types import register_node_type, register_relation_type
from ovsg.grounding.config import GroundingConfig
from ovsg.grounding.engine import Grounder, GroundingError, GroundingResult
from ovsg.parsing import SceneVocabulary, create_parser, parse_query
from ovsg.query.dsl import DSLError, format_dsl, parse_dsl
from ovsg.query.graph import QueryEdge, QueryGraph, QueryNode
from ovsg.scenes import SceneFileError, SceneSpec, load_scene_spec
from ovsg.scorers import SCORERS
from ovsg.spatial.scorer import SPATIAL_SCORERS, SpatialScorer

__version__ = "0.1.0"

__all__ = [
    "ENCODERS",
    "SCORERS",
    "SPATIAL_SCORERS",
    "DSLError",
    "EncoderConfig",
    "EncoderSet",
    "Grounder",
    "GroundingConfig",
    "GroundingError",
    "GroundingResult",
    "Node",
    "QueryEdge",
    "QueryGraph",
    "QueryNode",
    "Relation",
    "SceneFileError",
    "SceneGraph",
    "SceneSpec",
    "SceneVocabulary",
    "SpatialScorer",
    "TextEncoder",
    "create_encoder",
    "create_model",
    "export",
    "list_models",
    "load",
    "create_parser",
    "format_dsl",
    "load_scene",
    "load_scene_spec",
    "parse_dsl",
    "parse_query",
    "register_node_type",
    "register_relation_type",
]


#: Model API (torch), imported on first use so that ``import ovsg`` stays light.
_MODEL_API = ("create_model", "export", "load", "list_models")


def __getattr__(name: str) -> object:
    if name in _MODEL_API:
        from ovsg import models

        return getattr(models, name)
    raise AttributeError(f"module 'ovsg' has no attribute {name!r}")


def load_scene(
    source: str | Path,
    encoders: EncoderSet | None = None,
    data_root: str | Path | None = None,
) -> SceneGraph:
    """Load and encode a scene: a scene JSON file, ``scannet:<scene_id>``, ``FORMAT:PATH`` or ``demo``."""
    return load_scene_spec(source, data_root).build(encoders or EncoderSet.from_config())
