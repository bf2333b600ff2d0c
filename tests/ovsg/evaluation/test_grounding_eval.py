"""The per-item prediction of the referring-expression benchmarks: records, unread parts, failures, the report."""

from __future__ import annotations

from types import SimpleNamespace

from ovsg.evaluation.grounding_eval import GroundingItem, Prediction, predict_item, summarize
from ovsg.parsing.base import ParsedQuery
from ovsg.query.graph import QueryGraph, QueryNode

ITEM = GroundingItem("scene0000_00", 7, "the mug, you know, the blue one", {"view": "view-independent"})


class _Grounder:
    def __init__(self, answer: int | None) -> None:
        self.answer = answer

    def ground(self, query: QueryGraph, top_k: int) -> list[SimpleNamespace]:
        if self.answer is None:
            raise ValueError("scene has no agent nodes")
        return [SimpleNamespace(node=SimpleNamespace(id=self.answer))]


def _parse_to(graph: QueryGraph | None, unread: tuple[str, ...] = ()):
    def build(item: GroundingItem, scene: object) -> ParsedQuery:
        if graph is None:
            raise ValueError("could not find what to look for")
        return ParsedQuery(graph, unread)

    return build


def test_a_parsed_item_keeps_what_the_parser_could_not_read():
    p = predict_item(ITEM, None, _Grounder(7), _parse_to(QueryGraph(QueryNode("mug")), ("word 'know'",)))
    assert p.correct and p.unread == ("word 'know'",)
    record = p.to_record()
    assert record["parsed"] and record["unread"] == ["word 'know'"] and record["graph"] == "target @ mug {object}"
    plain = predict_item(ITEM, None, _Grounder(3), _parse_to(QueryGraph(QueryNode("mug"))))
    assert plain.unread == () and not plain.correct and plain.to_record()["predicted_id"] == 3


def test_parse_and_grounding_failures_are_predictions_with_their_message():
    not_parsed = predict_item(ITEM, None, _Grounder(7), _parse_to(None))
    assert not_parsed.graph is None and not_parsed.unread == ("could not find what to look for",)
    assert not_parsed.to_record()["parsed"] is False and not not_parsed.correct
    not_grounded = predict_item(ITEM, None, _Grounder(None), _parse_to(QueryGraph(QueryNode("mug"))))
    assert not_grounded.graph is not None and not_grounded.error == "scene has no agent nodes"
    assert not_grounded.predicted is None and not_grounded.unread == ()


def test_summary_counts_failures_as_misses():
    predictions = [
        Prediction(ITEM, QueryGraph(QueryNode("mug")), 7),
        Prediction(ITEM, QueryGraph(QueryNode("mug")), 3),
        Prediction(ITEM, error="could not find what to look for", unread=("could not find what to look for",)),
    ]
    report = summarize(predictions, "likelihood", 1.234)
    assert report["accuracy"] == 33.33 and report["n"] == 3 and report["failed_to_parse"] == 1
    assert report["breakdown"] == {"view": {"view-independent": {"accuracy": 33.33, "n": 3}}}
    assert report["method"] == "likelihood" and report["seconds"] == 1.2
