"""The query parser interface and registry: natural language (or anything else) to a ``QueryGraph``."""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Any

from ovsg.parsing.vocabulary import SceneVocabulary
from ovsg.query.graph import QueryGraph
from ovsg.registry import Registry


@dataclass(frozen=True)
class ParsedQuery:
    """A query graph and what of the text did not make it into the graph (so a user can see it)."""

    graph: QueryGraph
    #: One line per thing not read: "word 'purple'", "relation 'between': ...", "the sentence shape (...)".
    unread: tuple[str, ...] = ()


class QueryParser(ABC):
    """Turns a query text into a query graph; ``ValueError`` when the text names nothing to look for."""

    @abstractmethod
    def parse(self, text: str, vocabulary: SceneVocabulary | None = None) -> QueryGraph:
        """Parse one query; ``vocabulary`` (the scene's names) helps decide what a word refers to."""

    def parse_with_report(self, text: str, vocabulary: SceneVocabulary | None = None) -> ParsedQuery:
        """``parse``, plus what was not read; a parser that reads all or nothing reports nothing."""
        return ParsedQuery(self.parse(text, vocabulary))


PARSERS: Registry[type[QueryParser]] = Registry("query parser")


def create_parser(name: str, **options: Any) -> QueryParser:
    """A parser by registry name ("offline", "llm"); ``options`` go to its constructor."""
    return PARSERS.get(name)(**options)
