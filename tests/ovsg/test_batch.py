"""Batch mode: ``ovsg ground SCENE --queries FILE`` writes one JSONL line per query, as ``--json`` would."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from ovsg.cli import main

QUERIES = ["the cup closest to the sofa", "target @ cup; zoro {agent} -- likes [abstract] -- cup"]


def _single(capsys, query: str) -> dict:
    assert main(["ground", "demo", query, "--json", "--top-k", "2"]) == 0
    return json.loads(capsys.readouterr().out)


def test_text_file_gives_the_documents_of_ground_json(tmp_path: Path, capsys, encoders) -> None:
    queries = tmp_path / "queries.txt"
    queries.write_text(f"{QUERIES[0]}\n\n{QUERIES[1]}\ntarget @ cup; cup -- on\n")
    out = tmp_path / "out.jsonl"
    assert main(["ground", "demo", "--queries", str(queries), "--top-k", "2", "-o", str(out)]) == 1
    assert "1 of 3 queries could not be grounded" in capsys.readouterr().err
    lines = [json.loads(line) for line in out.read_text().splitlines()]
    assert [line["id"] for line in lines] == [1, 3, 4]  # ids are line numbers
    assert lines[0] == {"id": 1, **_single(capsys, QUERIES[0])}
    assert lines[1] == {"id": 3, **_single(capsys, QUERIES[1])}
    assert lines[2]["query"] == "target @ cup; cup -- on" and "line 2: expected" in lines[2]["error"]


def test_jsonl_file_keeps_ids(tmp_path: Path, capsys, encoders) -> None:
    queries = tmp_path / "queries.jsonl"
    queries.write_text("\n".join(json.dumps({"id": f"q{i}", "query": q}) for i, q in enumerate(QUERIES)) + "\n")
    assert main(["ground", "demo", "--queries", str(queries)]) == 0
    lines = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert [(line["id"], line["query"]) for line in lines] == [("q0", QUERIES[0]), ("q1", QUERIES[1])]


@pytest.mark.parametrize(
    "content,args,message",
    [
        ('{"query": "the cup"}\n{"text": "the sofa"}\n', [], "line 2: expected an object"),
        ('{"query": "the cup"\n', [], "line 1: not valid JSON"),
        ("\n\n", [], "no queries"),
        ("the cup\n", ["the sofa"], "either QUERY or --queries"),
    ],
)
def test_bad_queries_file_is_one_line_error(tmp_path: Path, capsys, content: str, args: list, message: str) -> None:
    queries = tmp_path / "queries.txt"
    queries.write_text(content)
    assert main(["ground", "demo", *args, "--queries", str(queries)]) == 2
    assert message in capsys.readouterr().err
