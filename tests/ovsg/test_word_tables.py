"""Word tables: every packaged file loads, and a table of the wrong shape is one clear error."""

from __future__ import annotations

import json
from typing import Literal, TypedDict

import pytest

from ovsg.word_tables import DATA_DIR, WordTables, check_shape


class _Row(TypedDict):
    pattern: str


class _Entry(_Row, total=False):
    alone: str


def _tables(tmp_path, doc) -> WordTables:
    path = tmp_path / "t.json"
    path.write_text(json.dumps(doc))
    return WordTables(path)


def test_packaged_tables_load():
    import ovsg.benchmarks.emulated.vocabulary as emulated
    import ovsg.parsing.lexicon as lexicon
    import ovsg.spatial.keywords as keywords

    assert lexicon.SPATIAL and keywords.FILLER and emulated.AGENT_NAMES
    for name in ("parser_lexicon", "spatial_keywords", "emulated_words"):
        assert (DATA_DIR / f"{name}.json").is_file()


def test_shapes_are_checked_with_where_they_fail():
    check_shape({"a": ["x", "y"]}, dict[str, list[str]], "t")
    check_shape([{"pattern": "p"}, {"pattern": "q", "alone": "leftmost"}], list[_Entry], "t")
    check_shape({"w": None, "v": "x"}, dict[str, str | None], "t")
    check_shape([["clause", "{agent} likes"]], list[tuple[Literal["clause", "prefix"], str]], "t")
    with pytest.raises(ValueError, match=r"t\['a'\]\[1\]: expected a non-empty string, got 3"):
        check_shape({"a": ["x", 3]}, dict[str, list[str]], "t")
    with pytest.raises(ValueError, match=r"t\[0\]: expected a non-empty string, got ''"):
        check_shape([""], list[str], "t")
    with pytest.raises(ValueError, match=r"t\[1\]: missing key\(s\) \['pattern'\], unknown key\(s\) \['alon'\]"):
        check_shape([{"pattern": "p"}, {"alon": "x"}], list[_Entry], "t")
    with pytest.raises(ValueError, match=r"t\[0\]\[0\]: expected one of 'clause', 'prefix', got 'suffix'"):
        check_shape([["suffix", "x"]], list[tuple[Literal["clause", "prefix"], str]], "t")
    with pytest.raises(ValueError, match=r"t: expected int, got True"):
        check_shape(True, int, "t")


def test_files_name_missing_unknown_and_malformed_tables(tmp_path):
    tables = _tables(tmp_path, {"note": "n", "words": ["a"], "extra": []})
    assert tables.take("words", list[str]) == ["a"]
    with pytest.raises(ValueError, match=r"t.json: no table 'colours'"):
        tables.take("colours", list[str])
    with pytest.raises(ValueError, match=r"t.json: unknown table\(s\) extra"):
        tables.close()
    with pytest.raises(ValueError, match=r"t.json: words: expected dict"):
        _tables(tmp_path, {"note": "n", "words": ["a"]}).take("words", dict[str, str])
    with pytest.raises(ValueError, match="expected a JSON object with a 'note'"):
        _tables(tmp_path, ["a"])
    (tmp_path / "bad.json").write_text("{oops")
    with pytest.raises(ValueError, match="bad.json: not valid JSON"):
        WordTables(tmp_path / "bad.json")
    with pytest.raises(FileNotFoundError, match="nope.json is missing"):
        WordTables(tmp_path / "nope.json")
