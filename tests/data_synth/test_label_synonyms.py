"""The packaged ScanNet label table is what data_synth/label_synonyms.py builds from ScanNet's category table."""

from __future__ import annotations

import json

import pytest

from data_synth.label_synonyms import OUT, build_table
from ovsg.scenes.scannet import default_data_root

TSV = default_data_root() / "scannet" / "scannetv2-labels.combined.tsv"


@pytest.mark.skipif(not TSV.is_file(), reason=f"ScanNet's category table not found at {TSV}")
def test_packaged_table_is_the_built_one() -> None:
    assert json.loads(OUT.read_text(encoding="utf-8")) == build_table(TSV)


def test_a_table_keeps_only_names_that_differ(tmp_path) -> None:
    tsv = tmp_path / "labels.tsv"
    tsv.write_text(
        "raw_category\tcategory\tnyuClass\nDoors\tdoor\tdoor\nchair\tchair\tchair\n"
        "wardrobe cabinet\twardrobe \twardrobe\ntrash can\ttrash can\tgarbage bin\nobject\tobject\t\n",
        encoding="utf-8",
    )
    table = build_table(tsv)
    assert table["canonical"] == {"doors": "door", "wardrobe cabinet": "wardrobe"}
    assert table["groups"] == {"doors": "door", "trash can": "garbage bin", "wardrobe cabinet": "wardrobe"}
