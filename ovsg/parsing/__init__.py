"""Natural-language queries to query graphs: an offline parser (spaCy + grammar) and an LLM parser.

``parse_query`` is the entry point the CLI uses; ``create_parser`` builds a parser by name.
Importing this package does not import spaCy: the offline parser loads it on first use.
"""

from __future__ import annotations

import functools
import re

from ovsg.parsing.base import PARSERS, ParsedQuery, QueryParser, create_parser
from ovsg.parsing.llm import LLMConfig, LLMParser, LLMParserError
from ovsg.parsing.offline import OfflineParser, time_offline_parse
from ovsg.parsing.vocabulary import SceneVocabulary
from ovsg.query.dsl import parse_dsl
from ovsg.query.graph import QueryGraph

__all__ = [
    "PARSERS",
    "LLMConfig",
    "ParsedQuery",
    "LLMParser",
    "LLMParserError",
    "OfflineParser",
    "QueryParser",
    "SceneVocabulary",
    "create_parser",
    "looks_like_dsl",
    "parse_query",
    "parse_query_with_report",
    "time_offline_parse",
]

_DSL_TARGET = re.compile(r"\btarget\s*@", re.IGNORECASE)
#: Longest query read, in characters (the longest ScanRefer description is under 500).
MAX_QUERY_LENGTH = 2000


def looks_like_dsl(text: str) -> bool:
    """Whether ``text`` is DSL rather than English: it has a ``target @`` line."""
    return bool(_DSL_TARGET.search(text))


@functools.cache
def _parser(name: str) -> QueryParser:
    return create_parser(name)


def parse_query(
    text: str, parser: str = "offline", vocabulary: SceneVocabulary | None = None, dsl: bool | None = None
) -> QueryGraph:
    """A query graph from DSL or natural-language text.

    Args:
        text: the query.
        parser: registry name of the natural-language parser ("offline", "llm"); one instance per process.
        vocabulary: the scene's names, which help the parser decide what a word refers to.
        dsl: True to read ``text`` as DSL, False as natural language, None to decide by whether it
            has a ``target @`` line.
    """
    return parse_query_with_report(text, parser, vocabulary, dsl).graph


def parse_query_with_report(
    text: str, parser: str = "offline", vocabulary: SceneVocabulary | None = None, dsl: bool | None = None
) -> ParsedQuery:
    """``parse_query``, plus what of an English query the parser could not read (DSL is read whole or refused)."""
    if len(text) > MAX_QUERY_LENGTH:
        raise ValueError(
            f"the query is {len(text):,} characters long; at most {MAX_QUERY_LENGTH:,} are read "
            f"(it starts {text[:40]!r})"
        )
    if dsl is None:
        dsl = looks_like_dsl(text)
    if dsl:
        return ParsedQuery(parse_dsl(text))
    return _parser(parser).parse_with_report(text, vocabulary)
