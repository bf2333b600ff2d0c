"""The query parser interface and registry: natural language (or anything else) to a ``QueryGraph``."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Any

from ovsg.parsing.vocabulary import SceneVocabulary
from ovsg.query.graph import QueryGraph
from ovsg.registry import Registry


class QueryParser(ABC):
    """Turns a query text into a query graph; ``ValueError`` when the text cannot be read."""

    @abstractmethod
    def parse(self, text: str, vocabulary: SceneVocabulary | None = None) -> QueryGraph:
        """Parse one query; ``vocabulary`` (the scene's names) helps decide what a word refers to."""


PARSERS: Registry[type[QueryParser]] = Registry("query parser")


def create_parser(name: str, **options: Any) -> QueryParser:
    """A parser by registry name ("offline", "llm"); ``options`` go to its constructor."""
    return PARSERS.get(name)(**options)
