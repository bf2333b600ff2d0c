"""``ovsg convert`` writes what ``FORMAT:PATH`` loads, and ``ovsg ground`` answers on both."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from ovsg.cli import main
from ovsg.scenes import load_scene_file, load_scene_spec
from ovsg.scenes.formats.scanrefer_boxes import LABELS_FILE
from tests.ovsg.scenes.formats.samples import (
    conceptgraphs_object,
    sample_objects,
    write_conceptgraphs_map,
    write_label_table,
    write_ovir3d,
    write_scannet_scan,
)

pytest.importorskip("plyfile")
CLASSES = ["table", "mug", "chair"]


def _input(fmt: str, tmp_path: Path) -> Path:
    """A sample of the format: a table, a mug on it and a chair (ids 0, 1, 2; ScanRefer: table 0, chair 3)."""
    objects = sample_objects(np.random.default_rng(11))
    if fmt == "conceptgraphs":
        entries = [conceptgraphs_object(o, i, CLASSES) for i, o in enumerate(objects)]
        return write_conceptgraphs_map(tmp_path / "pcd_room.pkl.gz", entries, CLASSES)
    if fmt == "ovir3d":
        return write_ovir3d(tmp_path, objects)
    if fmt == "scannet-scan":
        return write_scannet_scan(tmp_path, objects)
    rows = np.array([[0.6, 0.4, 0.375, 1.2, 0.8, 0.75, 7, 0], [1.75, 0.25, 0.45, 0.5, 0.5, 0.9, 5, 3]])
    np.save(tmp_path / "scene0999_00_aligned_bbox.npy", rows)
    return tmp_path / "scene0999_00_aligned_bbox.npy"


def _nodes(spec) -> list[tuple]:
    return [
        (n.id, n.text, n.box.round(6).tolist(), n.color is None, n.feature is None, n.points is None)
        for n in spec.nodes
    ]


def _top(argv: list[str], capsys) -> dict:
    assert main([*argv, "--json", "--top-k", "1"]) == 0
    return json.loads(capsys.readouterr().out)["results"][0]


@pytest.mark.parametrize("fmt", ["conceptgraphs", "ovir3d", "scanrefer-boxes", "scannet-scan"])
def test_converted_scenes_load_as_the_direct_form_and_ground(fmt: str, tmp_path: Path, capsys) -> None:
    write_label_table(tmp_path / LABELS_FILE)
    source = _input(fmt, tmp_path)
    root = ["--data-root", str(tmp_path)]
    out = tmp_path / "scene.json"
    assert main(["convert", str(source), "--format", fmt, "-o", str(out), *root]) == 0
    assert f"wrote {out}" in capsys.readouterr().err
    direct = load_scene_spec(f"{fmt}:{source}", data_root=tmp_path)
    assert _nodes(load_scene_file(out)) == _nodes(direct)
    query = "the chair" if fmt == "scanrefer-boxes" else "the mug on the table"
    want = 3 if fmt == "scanrefer-boxes" else 1
    assert _top(["ground", f"{fmt}:{source}", query, *root], capsys)["id"] == want
    assert _top(["ground", str(out), query], capsys)["id"] == want


def test_an_unknown_format_lists_the_known_ones(tmp_path: Path, capsys) -> None:
    assert main(["show", "conceptgraph:map.pkl.gz"]) == 2
    said = capsys.readouterr().err
    assert "unknown scene format 'conceptgraph'; choose one of: conceptgraphs, ovir3d" in said
    with pytest.raises(SystemExit):
        main(["convert", "map.pkl.gz", "--format", "nope", "-o", str(tmp_path / "s.json")])
    assert "invalid choice: 'nope'" in capsys.readouterr().err


def test_nothing_is_written_when_the_input_does_not_load(tmp_path: Path, capsys) -> None:
    source = _input("conceptgraphs", tmp_path)
    out = tmp_path / "scene.json"
    source.write_bytes(b"\x1f\x8b broken")
    assert main(["convert", str(source), "--format", "conceptgraphs", "-o", str(out)]) == 2
    assert "not a readable gzip file of a ConceptGraphs map" in capsys.readouterr().err
    assert not out.exists()


def test_a_session_names_a_tools_scene_after_its_file(tmp_path: Path, encoders) -> None:
    """``ovsg serve FORMAT:PATH`` and batch mode load through the session, which needs a name without slashes."""
    from ovsg.session import Session

    write_label_table(tmp_path / LABELS_FILE)
    source = _input("scanrefer-boxes", tmp_path)
    scene = Session(encoders=encoders, data_root=tmp_path).load(f"scanrefer-boxes:{source}")
    assert scene.name == "scene0999_00_aligned_bbox" and [n.id for n in scene.spec.nodes] == [0, 3]
