"""Fuzzing the entry points: random and mutated scene files, DSL lines and English queries.

A seeded generator (no extra dependency) feeds ``CASES`` inputs into the scene loader, the
parsers and ``Grounder.ground``. The only outcomes allowed are a result, a warning through the
``ovsg`` loggers (one line), or a ``ValueError`` / ``FileNotFoundError`` with a one-line message
that quotes at most a line's worth of the input. Python warnings (numpy overflow, say) are errors.
"""

from __future__ import annotations

import copy
import json
import logging
import os
import random
import warnings
import zlib
from collections import Counter
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from ovsg.encoders.base import TextEncoder
from ovsg.encoders.encoder_set import EncoderSet
from ovsg.grounding.config import GroundingConfig
from ovsg.grounding.engine import Grounder
from ovsg.scenes import DEMO_SCENE, load_scene_file

#: Inputs per run, a quarter each: scene files, DSL, English, random text (``OVSG_FUZZ_CASES`` for a longer run).
CASES = int(os.environ.get("OVSG_FUZZ_CASES", "2000"))
SEED = 14
#: Longest one-line message allowed: a message quotes at most 80 characters of the input.
MAX_MESSAGE = 400

DSL_LINES = [
    "target @ cup; zoro {agent} -- likes [abstract] -- cup",
    "target @ cup {object}; cup -- right of [spatial] -- espresso machine {object}",
    "target @ book; book -- between -- lamp & mug",
    "target @ chair; chair -- closest to [superlative] -- door",
    "target @ chair; chair -- second leftmost [superlative]",
    "target @ box (brown, large); bag -- !on -- box",
    "target @ other cup; view @ sofa -> kitchen counter; cup -- left of -- sink",
    "target @ kettle # a comment; kettle -- behind -- cup",
]
ENGLISH = [
    "the mug that Nami loves, left of the sink",
    "find me the lamp standing next to the couch",
    "which cup is on the low table in the living room?",
    "Luffy's book on the shelf",
    "the chair farthest from the trash can",
    "facing the sofa, the cup to the right of the kettle",
    "the red kettle without a cup in front of it",
    "the larger of the two tables",
]
WORDS = [
    "the",
    "cup",
    "of",
    "left",
    "zoro",
    "!",
    "{",
    "}",
    "[",
    "]",
    "@",
    "--",
    "&",
    "->",
    ";",
    "#",
    "(",
    ")",
    "target",
    "view",
    "flibbers",
    "ünïcödé",
    "'",
    '"',
    "\\",
    "\t",
    "\n",
    "1e308",
    "-0",
    "NaN",
    "between",
    "not",
]


def _mutate_text(rng: random.Random, text: str) -> str:
    """One to four edits: delete, insert (a symbol or a word), duplicate a span, or swap case."""
    for _ in range(rng.randint(1, 4)):
        i = rng.randrange(len(text) + 1)
        op = rng.randrange(5)
        if op == 0 and text:
            text = text[:i] + text[i + rng.randint(1, 8) :]
        elif op == 1:
            text = text[:i] + rng.choice(WORDS) + text[i:]
        elif op == 2:
            text = text[:i] + " " + rng.choice(WORDS) + " " + text[i:]
        elif op == 3:
            text = text[:i] + text[i : i + rng.randint(1, 30)] * rng.randint(2, 40) + text[i:]
        else:
            text = text.swapcase()
    return text


def _random_text(rng: random.Random) -> str:
    size = rng.choice([0, 1, 5, 40, 300, 2500])
    alphabet = "abc xyz@-{}[]()!;#&>'\"\\\n\t0123456789.é漢字\u200b"
    return "".join(rng.choice(alphabet) for _ in range(size))


JUNK_VALUES: list[Any] = [
    None,
    True,
    -1,
    0,
    1e308,
    -1e308,
    1e5,
    3.5,
    "",
    "cup",
    "x" * 500,
    [],
    [1, 2],
    {},
    {"a": 1},
    [1e9, 0, 0],
    float("nan"),
    [[[]]],
]


def _paths(doc: Any, prefix: tuple = ()) -> list[tuple]:
    out = [prefix]
    if isinstance(doc, dict):
        for k, v in doc.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            out += _paths(v, (*prefix, i))
    return out


def _mutate_scene(rng: random.Random, base: dict[str, Any]) -> str:
    """A scene file's text: the demo scene with one to three tree edits, sometimes a text-level edit too."""
    doc = copy.deepcopy(base)
    for _ in range(rng.randint(1, 3)):
        path = rng.choice(_paths(doc)[1:])
        parent = doc
        for key in path[:-1]:
            parent = parent[key]
        op = rng.randrange(4)
        if op == 0:
            parent[path[-1]] = copy.deepcopy(rng.choice(JUNK_VALUES))
        elif op == 1:
            del parent[path[-1]]
        elif op == 2 and isinstance(parent, list):
            parent.append(copy.deepcopy(parent[path[-1]]))  # a duplicate entry (its id too)
        elif isinstance(parent, dict):
            parent[rng.choice(["colour", "extra", "box", "label", "front"])] = copy.deepcopy(rng.choice(JUNK_VALUES))
    text = json.dumps(doc)
    if rng.random() < 0.2:
        text = _mutate_text(rng, text)
    if rng.random() < 0.05:
        text = "[" * rng.choice([40, 5000]) + text
    return text


class _OneLineWarnings(logging.Handler):
    def __init__(self) -> None:
        super().__init__(logging.WARNING)
        self.count = 0

    def emit(self, record: logging.LogRecord) -> None:
        message = record.getMessage()
        assert "\n" not in message, f"a warning of several lines: {message[:200]!r}"
        assert len(message) <= 2 * MAX_MESSAGE, f"a warning of {len(message)} characters: {message[:200]!r}"
        self.count += 1


class HashEncoder(TextEncoder):
    """A stub: each word a fixed random direction (crc32-seeded), a text the normalised sum. Fast, deterministic."""

    encoder_id = "hash:test"
    dim = 32

    def _encode_batch(self, texts: list[str]) -> np.ndarray:
        out = np.zeros((len(texts), self.dim), dtype=np.float32)
        for row, text in zip(out, texts):
            for word in text.lower().split():
                row += np.random.default_rng(zlib.crc32(word.encode("utf-8"))).standard_normal(self.dim)
            norm = np.linalg.norm(row)
            row /= norm if norm > 0 else 1.0
        return out


@pytest.fixture(scope="module")
def stub_encoders() -> EncoderSet:
    stub = HashEncoder()
    return EncoderSet(object=stub, name=stub, words=stub)


@pytest.fixture(scope="module")
def grounder(stub_encoders) -> Grounder:
    """The demo scene on stub encoders with the rule scorer: thousands of queries in seconds."""
    return Grounder(load_scene_file(DEMO_SCENE).build(stub_encoders), GroundingConfig(top_k=2, spatial_scorer="rules"))


@pytest.fixture(scope="module")
def real_grounder(demo_graph) -> Grounder:
    """The default: packaged encoders and the SRP (a sample of the queries goes through it)."""
    return Grounder(demo_graph, GroundingConfig(top_k=2))


def test_fuzz_inputs_end_in_a_result_a_warning_or_a_one_line_error(
    grounder, real_grounder, stub_encoders, tmp_path: Path
):
    rng = random.Random(SEED)
    base = json.loads(DEMO_SCENE.read_text())
    scene_file = tmp_path / "scene.json"

    def load_and_ground(text: str) -> None:
        scene_file.write_text(text, encoding="utf-8")
        spec = load_scene_file(scene_file)
        Grounder(spec.build(stub_encoders), grounder.config, grounder.spatial).ground("target @ cup")

    def ground(text: str) -> None:
        # one query in fifty through the packaged encoders and the SRP, the rest on the stubs
        (real_grounder if rng.random() < 0.02 else grounder).ground(text)

    kinds: list[tuple[str, Callable[[], str], Callable[[str], object]]] = [
        ("scene", lambda: _mutate_scene(rng, base), load_and_ground),
        ("dsl", lambda: _mutate_text(rng, rng.choice(DSL_LINES)), ground),
        ("english", lambda: _mutate_text(rng, rng.choice(ENGLISH)), ground),
        ("random", lambda: _random_text(rng), ground),
    ]
    outcomes: Counter[str] = Counter()
    handler = _OneLineWarnings()
    logger = logging.getLogger("ovsg")
    logger.addHandler(handler)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            for case in range(CASES):
                kind, make, feed = kinds[case % len(kinds)]
                text = make()
                try:
                    feed(text)
                    outcomes[f"{kind}: result"] += 1
                except (ValueError, FileNotFoundError) as err:
                    message = str(err)
                    assert message and "\n" not in message, f"case {case} ({kind}): {message[:300]!r}"
                    assert len(message) <= MAX_MESSAGE, f"case {case} ({kind}): {len(message)} chars: {message[:300]!r}"
                    outcomes[f"{kind}: error"] += 1
                except Exception as err:  # anything else is a bug: say which input
                    pytest.fail(f"case {case} ({kind}) {text[:300]!r}: {type(err).__name__}: {err}")
    finally:
        logger.removeHandler(handler)
        # every kind reaches a result and the loaders and the DSL reach errors (the English parser never gives up)
    assert all(outcomes[f"{kind}: result"] > 0 for kind in ("scene", "dsl", "english", "random")), outcomes
    assert all(outcomes[f"{kind}: error"] > 0 for kind in ("scene", "dsl", "random")), outcomes
