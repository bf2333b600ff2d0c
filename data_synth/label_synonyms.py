"""Build ``ovsg/data/scannet_label_synonyms.json`` from ScanNet's category table.

``scannetv2-labels.combined.tsv`` (``<data root>/scannet/``, ScanNet's terms of use) maps each
raw category a scan may carry ("kitchen cabinets", "doors", "wardrobe closet") to a cleaned
``category`` ("kitchen cabinet", "door", "wardrobe") and to the NYU class of its category group
(``nyuClass``: "trash can" and "recycling bin" are a "garbage bin", "tv" a "television"). The tables
keep only those label names, where they differ: a derived list of names, not the data. Deterministic; run it again when
the TSV changes:

    python -m data_synth.label_synonyms [--tsv PATH] [--out PATH]
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

from ovsg.scenes.scannet import default_data_root
from ovsg.word_tables import DATA_DIR

OUT = DATA_DIR / "scannet_label_synonyms.json"
NOTE = (
    "ScanNet raw categories and the category each stands for, where they differ (plural forms, variants: "
    "'kitchen cabinets' -> 'kitchen cabinet', 'wardrobe closet' -> 'wardrobe'), from ScanNet's "
    "scannetv2-labels.combined.tsv (columns raw_category, category); and 'groups': the NYU class of each raw "
    "category's group where it differs (column nyuClass: 'trash can' -> 'garbage bin', 'tv' -> 'television'). "
    "Built by data_synth/label_synonyms.py; read by ovsg.grounding.scene_names, which also merges spaces "
    "('arm chair'/'armchair') and plural endings."
)


def build_table(tsv: Path) -> dict[str, object]:
    """The table document: ``{"note", "canonical": {raw category: category}, "groups": {raw category: NYU
    class}}``, sorted."""
    with tsv.open(encoding="utf-8", newline="") as f:
        rows = list(csv.DictReader(f, delimiter="\t"))
    tables: dict[str, dict[str, str]] = {"canonical": {}, "groups": {}}
    for row in rows:
        raw = " ".join(row["raw_category"].lower().split())
        for table, column in (("canonical", "category"), ("groups", "nyuClass")):
            other = " ".join(row[column].lower().split())
            if raw and other and raw != other:
                tables[table][raw] = other
    return {"note": NOTE, **{name: dict(sorted(table.items())) for name, table in tables.items()}}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tsv", type=Path, default=default_data_root() / "scannet" / "scannetv2-labels.combined.tsv")
    parser.add_argument("--out", type=Path, default=OUT)
    args = parser.parse_args(argv)
    if not args.tsv.is_file():
        raise SystemExit(f"ScanNet category table {str(args.tsv)!r} not found; pass --tsv PATH")
    args.out.write_text(json.dumps(build_table(args.tsv), indent=1) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
