"""A warm grounding session: scenes loaded once, encoders and spatial scorers shared by every query.

The server and batch mode ground through a ``Session``. Encoders keep per-process caches,
spaCy's pipeline and the SRP are not documented as thread-safe, so one lock serialises
everything that touches them (a query takes milliseconds; serialising costs less than
guessing which library tolerates threads).
"""

from __future__ import annotations

import argparse
import re
import threading
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ovsg.encoders.encoder_set import EncoderSet
from ovsg.graph.scene_graph import SceneGraph
from ovsg.grounding.config import GroundingConfig
from ovsg.grounding.documents import ground_document, parse_document
from ovsg.grounding.engine import Grounder, GroundingResult
from ovsg.parsing import ParsedQuery, SceneVocabulary, parse_query_with_report
from ovsg.query.graph import QueryGraph
from ovsg.scenes import SceneSpec, load_scene_spec, source_name
from ovsg.spatial.frames import FrameName
from ovsg.spatial.scorer import SpatialScorer

#: What a scene may be called (it is a URL path segment of the server: DELETE /scenes/{name}).
SCENE_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.:-]{0,63}")


class UnknownSceneError(LookupError):
    """A scene name the session has not loaded; the message lists the loaded ones."""


@dataclass(frozen=True)
class GroundOptions:
    """How to ground one query: the flags of ``ovsg ground`` that the server and batch mode take too."""

    method: str = GroundingConfig.method
    top_k: int = GroundingConfig.top_k
    parser: str = "offline"
    spatial_scorer: str = GroundingConfig.spatial_scorer
    frame: FrameName = GroundingConfig.frame
    #: True reads the query as DSL, False as English, None by whether it has a ``target @`` line.
    dsl: bool | None = None
    ablate: tuple[str, ...] = ()

    @classmethod
    def from_args(cls, args: argparse.Namespace) -> GroundOptions:
        """From the flags of ``ovsg ground`` (those a command lacks keep their defaults)."""
        return cls(
            method=getattr(args, "method", cls.method),
            top_k=getattr(args, "top_k", cls.top_k),
            parser=getattr(args, "parser", cls.parser),
            spatial_scorer=getattr(args, "spatial_scorer", cls.spatial_scorer),
            frame=getattr(args, "frame", cls.frame),
            dsl=True if getattr(args, "dsl", False) else None,
            ablate=tuple(getattr(args, "ablate", ())),
        )

    def config(self) -> GroundingConfig:
        return GroundingConfig(
            method=self.method,
            spatial_scorer=self.spatial_scorer,
            frame=self.frame,
            top_k=self.top_k,
            ablate=self.ablate,
        )


@dataclass(frozen=True)
class LoadedScene:
    name: str
    #: Where it came from: what was typed (``demo``, ``scannet:<id>``, a path) or ``upload``.
    source: str
    spec: SceneSpec
    graph: SceneGraph
    vocabulary: SceneVocabulary

    def describe(self) -> dict[str, Any]:
        return {"name": self.name, "source": self.source, "title": self.spec.name, "nodes": len(self.spec.nodes)}


@dataclass(frozen=True)
class Answer:
    """One grounded query: what was parsed, the query graph that was grounded, the ranked results."""

    text: str
    parsed: ParsedQuery
    graph: QueryGraph
    options: GroundOptions
    results: list[GroundingResult]

    def document(self) -> dict[str, Any]:
        """Exactly what ``ovsg ground --json`` prints."""
        return ground_document(self.text, self.graph, self.parsed.unread, self.options.method, self.results)


@dataclass
class Session:
    """Scenes by name, one encoder set, one spatial scorer per kind, one lock."""

    encoders: EncoderSet = field(default_factory=EncoderSet.from_config)
    data_root: str | Path | None = None
    scenes: dict[str, LoadedScene] = field(default_factory=dict)
    lock: threading.RLock = field(default_factory=threading.RLock)
    _spatial: dict[tuple[str, bool], SpatialScorer] = field(default_factory=dict)

    def load(self, source: str, name: str | None = None) -> LoadedScene:
        """Load a scene as ``ovsg ground`` reads SCENE; unless named, it is called what was typed (a file by its
        stem)."""
        spec = load_scene_spec(source, data_root=self.data_root)
        if name is None:
            name = source_name(source)
        return self.add(scene_name(name), spec, source)

    def add(self, name: str, spec: SceneSpec, source: str) -> LoadedScene:
        """Encode a validated scene and keep it under ``name`` (replacing nothing: remove first)."""
        with self.lock:
            if name in self.scenes:
                raise ValueError(f"a scene named {name!r} is already loaded; delete it first or pick another name")
            scene = LoadedScene(name, source, spec, spec.build(self.encoders), SceneVocabulary.from_spec(spec))
            self.scenes[name] = scene
            return scene

    def remove(self, name: str) -> None:
        with self.lock:
            self.scene(name)
            del self.scenes[name]

    def scene(self, name: str) -> LoadedScene:
        found = self.scenes.get(name)
        if found is None:
            loaded = ", ".join(sorted(self.scenes)) or "none"
            raise UnknownSceneError(f"no scene named {name!r} is loaded (loaded: {loaded})")
        return found

    def spatial_scorer(self, config: GroundingConfig) -> SpatialScorer:
        """The configured spatial scorer, built once per name and furniture reading (see ``create_spatial_scorer``)."""
        key = (config.spatial_scorer, config.uses("furniture_relations"))
        with self.lock:
            if key not in self._spatial:
                self._spatial[key] = config.create_spatial_scorer()
            return self._spatial[key]

    def warm(self, options: GroundOptions = GroundOptions()) -> None:
        """Load what the first query would (the parser's model, the spatial scorer's weights) now."""
        with self.lock:
            self.parse("the cup on the table", options.parser)
            for scene in self.scenes.values():
                labels = list(dict.fromkeys(n.text for n in scene.spec.nodes if n.type == "object"))[:2]
                if len(labels) == 2:
                    self.answer(scene.name, f"target @ {labels[0]}; {labels[0]} -- near -- {labels[1]}", options)

    def answer(self, scene: str, text: str, options: GroundOptions) -> Answer:
        """Parse and ground one query in a loaded scene; ``ValueError`` for a query that cannot be read."""
        config = options.config()  # checks the options before anything is parsed
        with self.lock:
            loaded = self.scene(scene)
            parsed = parse_query_with_report(text, options.parser, loaded.vocabulary, dsl=options.dsl)
            results = Grounder(loaded.graph, config, self.spatial_scorer(config)).ground(parsed.graph)
        return Answer(text, parsed, parsed.graph, options, results)

    def ground(self, scene: str, text: str, options: GroundOptions) -> dict[str, Any]:
        """The JSON of ``ovsg ground SCENE TEXT --json`` with these options."""
        return self.answer(scene, text, options).document()

    def parse(self, text: str, parser: str = "offline", scene: str | None = None) -> dict[str, Any]:
        """The JSON of ``ovsg parse TEXT --json`` (with the scene's names when one is given)."""
        with self.lock:
            vocabulary = None if scene is None else self.scene(scene).vocabulary
            parsed = parse_query_with_report(text, parser, vocabulary, dsl=False)
        return parse_document(text, parser, parsed)


def scene_name(name: str) -> str:
    """``name`` if it can name a scene, else a ``ValueError`` saying what can."""
    if not SCENE_NAME.fullmatch(name):
        raise ValueError(
            f"scene name {name!r} is not allowed: use 1-64 letters, digits, '_', '.', ':' or '-', starting with a "
            "letter or digit"
        )
    return name
