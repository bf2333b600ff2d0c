"""Batch mode, ``ovsg ground SCENE --queries FILE``: many queries, encoders loaded once, JSONL out.

A queries file is text (one query per line; blank lines skipped) or JSONL (one object per line
with ``query`` and an optional ``id``). Each output line is ``{"id", ...}`` plus the document
``ovsg ground --json`` prints, or ``{"id", "query", "error"}`` for a query that cannot be grounded,
so one bad line does not lose the others.
"""

from __future__ import annotations

import json
import logging
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

from tqdm import tqdm

from ovsg.session import GroundOptions, Session

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class BatchQuery:
    id: Any
    text: str


def read_queries(path: str | Path) -> list[BatchQuery]:
    """The queries of a file; JSONL when its name ends in ``.jsonl`` or its first line is a JSON object."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"queries file {str(path)!r} does not exist")
    lines = [(n, line.strip()) for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1)]
    lines = [(n, line) for n, line in lines if line]
    if not lines:
        raise ValueError(f"{path}: no queries (the file is empty)")
    if path.suffix == ".jsonl" or lines[0][1].startswith("{"):
        return [_json_query(path, n, line) for n, line in lines]
    return [BatchQuery(n, line) for n, line in lines]


def _json_query(path: Path, n: int, line: str) -> BatchQuery:
    try:
        entry = json.loads(line)
    except json.JSONDecodeError as err:
        raise ValueError(f"{path}, line {n}: not valid JSON ({err})") from None
    if not isinstance(entry, dict) or not isinstance(entry.get("query"), str) or not entry["query"].strip():
        raise ValueError(f"{path}, line {n}: expected an object with a non-empty string 'query' (and optional 'id')")
    unknown = sorted(set(entry) - {"query", "id"})
    if unknown:
        raise ValueError(f"{path}, line {n}: unknown field(s) {', '.join(unknown)}; a line has 'query' and 'id'")
    return BatchQuery(entry.get("id", n), entry["query"])


def ground_batch(session: Session, scene: str, queries: list[BatchQuery], options: GroundOptions) -> Iterator[dict]:
    """One output document per query, in order."""
    for q in tqdm(queries, desc="grounding", unit="query", disable=None):
        try:
            yield {"id": q.id, **session.ground(scene, q.text, options)}
        except ValueError as err:
            log.warning("query %r (id %s): %s", q.text, q.id, err)
            yield {"id": q.id, "query": q.text, "error": str(err)}


def write_batch(documents: Iterator[dict], out: IO[str]) -> tuple[int, int]:
    """Write JSONL; (queries written, of which failed)."""
    written = failed = 0
    for doc in documents:
        out.write(json.dumps(doc) + "\n")
        written, failed = written + 1, failed + ("error" in doc)
    return written, failed
