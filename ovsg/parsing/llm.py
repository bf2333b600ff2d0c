"""The LLM parser: any OpenAI-compatible chat-completions endpoint, prompted few-shot as in the paper.

The paper parsed queries with GPT-3.5 and ~10 examples whose answer ends in the query
DSL (METHOD.md); this module does the same against any server that speaks the
chat-completions protocol (OpenAI, vLLM, llama.cpp's server, Ollama, LM Studio ...),
using only the standard library. The answer must parse as DSL; an invalid answer is
retried with the error shown to the model, and when every attempt fails the parser
raises ``LLMParserError`` or, if the config says so, falls back to the offline parser.

The API key is read from the environment at request time (``LLMConfig.api_key_env``),
sent only as ``Authorization: Bearer ...``, and never stored, logged or put in an error.
"""

from __future__ import annotations

import json
import logging
import os
import socket
import time
import urllib.error
import urllib.request
from dataclasses import dataclass
from typing import Any

from ovsg.parsing.base import PARSERS, QueryParser
from ovsg.parsing.vocabulary import SceneVocabulary
from ovsg.query.dsl import DSLError, format_dsl, parse_dsl
from ovsg.query.graph import QueryGraph
from ovsg.spatial.keywords import UnknownPhraseError
from ovsg.spatial.superlatives import read_superlative

log = logging.getLogger(__name__)

BASE_URL_ENV = "OVSG_LLM_BASE_URL"
MODEL_ENV = "OVSG_LLM_MODEL"
#: How many names of each kind the prompt lists from the scene vocabulary.
MAX_PROMPT_NAMES = 40


class LLMParserError(ValueError):
    """The LLM endpoint gave no valid DSL (unreachable, refused, timed out, or invalid answers)."""


class _Retryable(Exception):
    """A failed attempt worth repeating (timeout, connection error, HTTP 429/5xx, invalid answer)."""


@dataclass(frozen=True)
class LLMConfig:
    """Where and how to ask the model; the key itself is never part of the config."""

    #: Base URL of the API, e.g. ``http://127.0.0.1:8080/v1``; None reads ``$OVSG_LLM_BASE_URL``.
    base_url: str | None = None
    #: Model name sent in the request; None reads ``$OVSG_LLM_MODEL``.
    model: str | None = None
    #: Environment variable holding the API key; unset or empty sends no Authorization header.
    api_key_env: str = "OPENAI_API_KEY"
    #: Seconds to wait for one HTTP answer.
    timeout_s: float = 30.0
    #: Further attempts after the first (network errors, HTTP 429/5xx and invalid DSL are retried).
    retries: int = 2
    #: Parse with the offline parser when every attempt failed, instead of raising.
    fallback_to_offline: bool = False
    #: Pause before retry k is ``k * retry_backoff_s`` seconds.
    retry_backoff_s: float = 0.5

    def __post_init__(self) -> None:
        if self.timeout_s <= 0:
            raise ValueError(f"LLMConfig.timeout_s must be > 0 seconds, got {self.timeout_s}")
        if self.retries < 0:
            raise ValueError(f"LLMConfig.retries must be >= 0, got {self.retries}")
        if self.retry_backoff_s < 0:
            raise ValueError(f"LLMConfig.retry_backoff_s must be >= 0, got {self.retry_backoff_s}")

    def endpoint(self) -> str:
        """The chat-completions URL: the base URL (argument or environment) plus ``/chat/completions``."""
        base = (self.base_url or os.environ.get(BASE_URL_ENV, "")).strip()
        if not base:
            raise ValueError(
                f"the llm parser needs an endpoint: set ${BASE_URL_ENV} (e.g. http://127.0.0.1:8080/v1) "
                "or LLMConfig(base_url=...)"
            )
        if not base.startswith(("http://", "https://")):
            raise ValueError(f"the llm base URL must start with http:// or https://, got {base!r}")
        base = base.rstrip("/")
        return base if base.endswith("/chat/completions") else base + "/chat/completions"

    def model_name(self) -> str:
        model = (self.model or os.environ.get(MODEL_ENV, "")).strip()
        if not model:
            raise ValueError(f"the llm parser needs a model name: set ${MODEL_ENV} or LLMConfig(model=...)")
        return model


SYSTEM_PROMPT = """You turn a person's request to a robot into a query graph for finding one entity in a 3D scene.
Answer with the graph only, one line each, in this language:
  target @ NAME {TYPE}                       the entity to find
  NAME {TYPE} -- PHRASE [RELATION] -- NAME {TYPE}   a relation: the first entity PHRASE the second
  NAME {TYPE} -- PHRASE [spatial] -- NAME {TYPE} & NAME {TYPE}   "between" two entities
  NAME {TYPE} -- PHRASE [superlative]         a superlative of the entity alone ("largest")
TYPE is object, agent (a person or robot, by name) or region (a room or place).
RELATION is spatial (where: on, in, under, above, left of, right of, in front of, behind, near, between),
abstract (like, love, dislike, hate, own, prefer, use, neutral; the agent is the subject), or
superlative (closest to, farthest from, largest, smallest, tallest, leftmost, ...: compares candidates).
Rules: names are lower case, without articles, and keep their adjectives ("red mug"); plurals become
singular; "X's cup" means X owns it and "X's favourite cup" that X likes it; "with a lamp on it" means
the lamp is on the thing; "between two bottles" is "bottle & bottle"; drop words like "please" or
"can you find"."""

#: Few-shot examples after METHOD.md: (query, answer).
EXAMPLES: tuple[tuple[str, str], ...] = (
    (
        "Zoro's favourite mug, right of the espresso machine and left of the trash can, with a coffee kettle behind it",
        "target @ mug {object}\nzoro {agent} -- like [abstract] -- mug {object}\n"
        "mug {object} -- right of [spatial] -- espresso machine {object}\n"
        "mug {object} -- left of [spatial] -- trash can {object}\n"
        "coffee kettle {object} -- behind [spatial] -- mug {object}",
    ),
    (
        "I want to get the cracker box around the table in the kitchen",
        "target @ cracker box {object}\ncracker box {object} -- near [spatial] -- table {object}\n"
        "table {object} -- in [spatial] -- kitchen {region}",
    ),
    (
        "Can you find Mary's favourite coffee cup? It might be in the kitchen",
        "target @ coffee cup {object}\nmary {agent} -- like [abstract] -- coffee cup {object}\n"
        "coffee cup {object} -- in [spatial] -- kitchen {region}",
    ),
    (
        "which chair is closest to the door?",
        "target @ chair {object}\nchair {object} -- closest to [superlative] -- door {object}",
    ),
    (
        "the book between the lamp and the mug",
        "target @ book {object}\nbook {object} -- between [spatial] -- lamp {object} & mug {object}",
    ),
    (
        "the largest box in the bedroom",
        "target @ box {object}\nbox {object} -- largest [superlative]\n"
        "box {object} -- in [spatial] -- bedroom {region}",
    ),
    (
        "the table that is supporting the laptop",
        "target @ table {object}\nlaptop {object} -- on [spatial] -- table {object}",
    ),
    ("the plate Luffy dislikes", "target @ plate {object}\nluffy {agent} -- dislike [abstract] -- plate {object}"),
    (
        "the plant sandwiched between two bottles",
        "target @ plant {object}\nplant {object} -- between [spatial] -- bottle {object} & bottle {object}",
    ),
    ("where is Nami?", "target @ nami {agent}"),
)


def build_messages(text: str, vocabulary: SceneVocabulary | None = None) -> list[dict[str, str]]:
    """The chat messages of one request: instructions, the scene's names, the examples, the query."""
    system = SYSTEM_PROMPT
    if vocabulary is not None:
        parts = [
            f"{kind}: {', '.join(sorted(names)[:MAX_PROMPT_NAMES])}"
            for kind, names in (("agents", vocabulary.agents), ("regions", vocabulary.regions))
            if names
        ]
        if vocabulary.objects:
            parts.append(f"object labels: {', '.join(sorted(vocabulary.objects)[:MAX_PROMPT_NAMES])}")
        if parts:
            system += "\nThis scene has " + "; ".join(parts) + "."
    messages = [{"role": "system", "content": system}]
    for query, answer in EXAMPLES:
        messages += [{"role": "user", "content": query}, {"role": "assistant", "content": answer}]
    messages.append({"role": "user", "content": text})
    return messages


def read_answer(content: str) -> QueryGraph:
    """The query graph in a model's answer: its DSL lines, from the ``target @`` line on.

    Prose and code fences around the block are dropped; ``DSLError`` when no valid graph is there.
    """
    lines = [line.strip().strip("`").strip() for line in content.splitlines()]
    start = next((k for k, line in enumerate(lines) if line.lower().startswith("target") and "@" in line), None)
    if start is None:
        raise DSLError(f"the answer has no 'target @ NAME {{TYPE}}' line: {content[:200]!r}")
    block = [lines[start]] + [line for line in lines[start + 1 :] if "--" in line]
    graph = parse_dsl("\n".join(block))
    for edge in graph.edges:
        if edge.type == "superlative":
            try:
                read_superlative(edge.phrase)
            except UnknownPhraseError as err:
                raise DSLError(str(err)) from None
    return graph


@PARSERS.register("llm")
class LLMParser(QueryParser):
    """Few-shot parsing by a chat model behind an OpenAI-compatible endpoint."""

    def __init__(self, config: LLMConfig | None = None) -> None:
        self.config = config or LLMConfig()

    def parse(self, text: str, vocabulary: SceneVocabulary | None = None) -> QueryGraph:
        if not isinstance(text, str) or not text.strip():
            raise ValueError("the query is empty; say what to find, e.g. 'the cup on the kitchen table'")
        config = self.config
        try:
            return self._ask(text, vocabulary)
        except LLMParserError as err:
            if not config.fallback_to_offline:
                raise
            log.warning("%s; parsing with the offline parser instead", err)
        from ovsg.parsing.offline import OfflineParser

        return OfflineParser().parse(text, vocabulary)

    def _ask(self, text: str, vocabulary: SceneVocabulary | None) -> QueryGraph:
        config = self.config
        endpoint, model = config.endpoint(), config.model_name()
        messages = build_messages(text, vocabulary)
        attempts = config.retries + 1
        problem = "no attempt made"
        for attempt in range(1, attempts + 1):
            if attempt > 1:
                time.sleep((attempt - 1) * config.retry_backoff_s)
            log.info("llm parse: asking %s (model %s), attempt %d/%d", endpoint, model, attempt, attempts)
            try:
                content = self._complete(endpoint, model, messages)
            except _Retryable as err:
                problem = str(err)
                log.info("llm parse: attempt %d failed: %s", attempt, problem)
                continue
            try:
                graph = read_answer(content)
            except DSLError as err:
                problem = f"the model's answer is not valid DSL ({err})"
                log.info("llm parse: attempt %d: %s", attempt, problem)
                messages = [
                    *messages,
                    {"role": "assistant", "content": content},
                    {"role": "user", "content": f"That is not valid: {err}. Answer with the graph lines only."},
                ]
                continue
            log.info("llm parse: %r -> %s", text, format_dsl(graph).replace("\n", "; "))
            return graph
        raise LLMParserError(
            f"the llm parser got no valid query graph from {endpoint} (model {model}) in {attempts} attempt(s): "
            f"{problem}"
        )

    def _complete(self, endpoint: str, model: str, messages: list[dict[str, str]]) -> str:
        """One chat-completions request; the answer's text, or ``_Retryable``/``LLMParserError``."""
        key = os.environ.get(self.config.api_key_env, "").strip()
        headers = {"Content-Type": "application/json", "Accept": "application/json"}
        if key:
            headers["Authorization"] = f"Bearer {key}"
        body = json.dumps({"model": model, "messages": messages, "temperature": 0.0, "max_tokens": 300})
        request = urllib.request.Request(endpoint, data=body.encode("utf-8"), headers=headers, method="POST")
        try:
            with urllib.request.urlopen(request, timeout=self.config.timeout_s) as response:
                raw = response.read()
        except urllib.error.HTTPError as err:
            detail = _redact(err.read(300).decode("utf-8", "replace"), key)
            message = f"HTTP {err.code} from {endpoint}: {detail.strip() or err.reason}"
            if err.code == 429 or err.code >= 500:
                raise _Retryable(message) from None
            hint = f" (check ${self.config.api_key_env})" if err.code in {401, 403} else ""
            raise LLMParserError(f"the llm endpoint refused the request: {message}{hint}") from None
        except TimeoutError:
            raise _Retryable(f"no answer from {endpoint} within {self.config.timeout_s:g} s") from None
        except urllib.error.URLError as err:
            reason = err.reason
            if isinstance(reason, (TimeoutError, socket.timeout)):
                raise _Retryable(f"no answer from {endpoint} within {self.config.timeout_s:g} s") from None
            raise _Retryable(f"cannot reach {endpoint}: {_redact(str(reason), key)}") from None
        except OSError as err:
            raise _Retryable(f"connection to {endpoint} failed: {_redact(str(err), key)}") from None
        return _content(raw, endpoint, key)


def _content(raw: bytes, endpoint: str, key: str) -> str:
    """``choices[0].message.content`` of a chat-completions answer."""
    try:
        doc: Any = json.loads(raw)
        content = doc["choices"][0]["message"]["content"]
    except (ValueError, KeyError, IndexError, TypeError):
        start = _redact(raw[:200].decode("utf-8", "replace"), key)
        raise _Retryable(f"{endpoint} did not answer in the chat-completions format: {start!r}") from None
    if not isinstance(content, str):
        raise _Retryable(f"{endpoint} answered without message text")
    return content


def _redact(text: str, key: str) -> str:
    """``text`` with the API key blanked out (a server may echo the request back)."""
    return text.replace(key, "***") if key else text
