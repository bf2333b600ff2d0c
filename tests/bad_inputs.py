"""The README's bad-input table, made by running each command: ``python tests/bad_inputs.py [--write]``.

Each row is a real ``ovsg`` command line run through ``ovsg.cli.main`` (the function the ``ovsg``
entry point calls), in a scratch folder holding the broken files it names; the table shows the
exit code and what the command wrote to stderr. ``--write`` puts the table into README.md between
its markers; ``tests/test_bad_inputs.py`` fails when the README's table is not what the commands say.
"""

from __future__ import annotations

import contextlib
import gzip
import io
import json
import logging
import os
import pickle
import shutil
import sys
import tempfile
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
BEGIN, END = "<!-- bad-inputs: begin (python tests/bad_inputs.py --write) -->", "<!-- bad-inputs: end -->"
LONG_QUERY = "the cup near the " + "very " * 4000 + "big table"


@dataclass(frozen=True)
class Row:
    what: str  # the input, as the table shows it
    argv: list[str]
    env: dict[str, str] = field(default_factory=dict)


ROWS = [
    Row("`ovsg show deep.json`: JSON nested 100,000 levels", ["show", "deep.json"]),
    Row("`ovsg show far.json`: a box corner at 1e308", ["show", "far.json"]),
    Row("`ovsg show long.json`: a 40,000-character label", ["show", "long.json"]),
    Row("`ovsg show scenes`: a folder", ["show", "scenes"]),
    Row(
        "`ovsg show scannet:scene0000_00 --data-root passwd`", ["show", "scannet:scene0000_00", "--data-root", "passwd"]
    ),
    Row(
        "`OVSG_DATA_ROOT=passwd ovsg show scannet:scene0000_00`",
        ["show", "scannet:scene0000_00"],
        {"OVSG_DATA_ROOT": "passwd"},
    ),
    Row(
        "`ovsg eval referit3d --utterances u.csv --scenes passwd`",
        ["eval", "referit3d", "--utterances", "u.csv", "--scenes", "passwd"],
    ),
    Row(
        "`ovsg eval referit3d --utterances u.csv --limit 5 --sample 5`",
        ["eval", "referit3d", "--utterances", "u.csv", "--limit", "5", "--sample", "5"],
    ),
    Row(
        "`OVSG_GNN_CHECKPOINT=x.safetensors ovsg ground demo 'the cup' --method gnn`: random bytes beside a valid card",
        ["ground", "demo", "the cup", "--method", "gnn"],
        {"OVSG_GNN_CHECKPOINT": "x.safetensors"},
    ),
    Row("`ovsg ground nowhere.json 'the cup'`", ["ground", "nowhere.json", "the cup"]),
    Row(
        "`ovsg ground demo 'the cup' --encoder clip --clip-checkpoint ViT-B-32.pt`: no such file",
        ["ground", "demo", "the cup", "--encoder", "clip", "--clip-checkpoint", "ViT-B-32.pt"],
    ),
    Row("`ovsg ground demo 'target @ cup; cup -- on'`", ["ground", "demo", "target @ cup; cup -- on"]),
    Row("`ovsg ground demo 'asdf qwer'`", ["ground", "demo", "asdf qwer"]),
    Row(
        f"`ovsg ground demo 'the cup near the very very ... big table'` ({len(LONG_QUERY):,} characters)",
        ["ground", "demo", LONG_QUERY],
    ),
    Row("`ovsg ground demo 'the cup' --top-k 0`", ["ground", "demo", "the cup", "--top-k", "0"]),
    Row("`ovsg ground demo 'the cup' --method nope`", ["ground", "demo", "the cup", "--method", "nope"]),
    Row("`ovsg show demo --objects --label teapot`", ["show", "demo", "--objects", "--label", "teapot"]),
    Row(
        "`ovsg ground demo 'target @ cup; cup -- flibbers [spatial] -- table'`",
        ["ground", "demo", "target @ cup; cup -- flibbers [spatial] -- table", "--top-k", "1"],
    ),
    Row(
        "`ovsg ground demo \"'; DROP TABLE objects; --'\"`",
        ["ground", "demo", "'; DROP TABLE objects; --'", "--top-k", "1"],
    ),
    Row(
        "`ovsg ground demo 'die Tasse neben dem Sofa'`", ["ground", "demo", "die Tasse neben dem Sofa", "--top-k", "1"]
    ),
    Row(
        "`ovsg convert boxes.npy --format scanrefer-boxes -o s.json`: a (2, 7) array",
        ["convert", "boxes.npy", "--format", "scanrefer-boxes", "-o", "s.json"],
    ),
    Row(
        "`ovsg show scanrefer-boxes:nan_aligned_bbox.npy`: a NaN centre",
        ["show", "scanrefer-boxes:nan_aligned_bbox.npy"],
    ),
    Row(
        "`ovsg convert map.pkl.gz --format conceptgraphs -o s.json`: an object without `pcd_np`",
        ["convert", "map.pkl.gz", "--format", "conceptgraphs", "-o", "s.json"],
    ),
    Row("`ovsg show conceptgraphs:empty.pkl.gz`: an object with no points", ["show", "conceptgraphs:empty.pkl.gz"]),
    Row(
        "`ovsg ground conceptgraphs:evil.pkl.gz 'the cup'`: a pickle that would run `os.system`",
        ["ground", "conceptgraphs:evil.pkl.gz", "the cup"],
    ),
    Row("`ovsg show conceptgraph:map.pkl.gz`: a mistyped format", ["show", "conceptgraph:map.pkl.gz"]),
    Row(
        "`ovsg convert map.pkl.gz --format nope -o s.json`",
        ["convert", "map.pkl.gz", "--format", "nope", "-o", "s.json"],
    ),
]


class _RunsACommand:
    """Pickled, it names ``os.system``: what a malicious map would do on ``pickle.load``."""

    def __reduce__(self):
        return os.system, ("echo pwned > pwned.txt",)


def _gzip_pickle(path: Path, value: object) -> None:
    with gzip.open(path, "wb") as f:
        pickle.dump(value, f)


def _make_inputs(folder: Path) -> None:
    """The broken files the rows name."""
    demo = json.loads((ROOT / "ovsg" / "data" / "demo_scene.json").read_text())
    (folder / "deep.json").write_text("[" * 100_000 + "]" * 100_000)
    for name, change in (
        ("far.json", {"box": {"min": [0, 0, 0], "max": [1e308, 1, 1]}}),
        ("long.json", {"label": "mug " * 10_000}),
    ):
        doc = json.loads(json.dumps(demo))
        doc["objects"][0].update(change)
        (folder / name).write_text(json.dumps(doc))
    (folder / "scenes").mkdir()
    (folder / "passwd").write_text("root:x:0:0:root:/root:/bin/bash\n")
    (folder / "u.csv").write_text("scan_id,target_id,utterance\nscene0000_00,1,the chair near the door\n")
    shutil.copy(ROOT / "checkpoints" / "gnn" / "gnn_base.json", folder / "x.json")
    (folder / "x.safetensors").write_bytes(bytes(range(256)) * 20)
    np.save(folder / "boxes.npy", np.ones((2, 7)))
    np.save(folder / "nan_aligned_bbox.npy", np.array([[np.nan, 0, 0, 1, 1, 1, 5, 0]]))
    _gzip_pickle(folder / "map.pkl.gz", {"objects": [{"class_name": "mug", "clip_ft": np.ones(4, np.float32)}]})
    _gzip_pickle(folder / "empty.pkl.gz", {"objects": [{"class_name": "mug", "pcd_np": np.zeros((0, 3))}]})
    _gzip_pickle(folder / "evil.pkl.gz", {"objects": [_RunsACommand()]})


@contextlib.contextmanager
def _environment(env: dict[str, str]) -> Iterator[None]:
    saved = {k: os.environ.get(k) for k in env}
    os.environ.update(env)
    try:
        yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def run_row(row: Row) -> tuple[int, list[str]]:
    """Exit code and stderr lines of one command, run in this process (its log lines included)."""
    from ovsg.cli import main

    root = logging.getLogger()
    handlers, level = root.handlers[:], root.level
    root.handlers = []  # so that main's logging.basicConfig writes to the captured stderr
    err = io.StringIO()
    try:
        with _environment(row.env), contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            try:
                code = main(row.argv)
            except SystemExit as exit_:  # argparse's usage errors
                code = int(exit_.code or 0)
    finally:
        root.handlers, root.level = handlers, level
    lines = [line for line in err.getvalue().splitlines() if line.startswith("ovsg")]
    return code, lines


def table() -> str:
    """The markdown table: input, exit code, what stderr says."""
    out = ["| input | exit | stderr |", "|---|---:|---|"]
    cwd = Path.cwd()
    with tempfile.TemporaryDirectory() as tmp:
        _make_inputs(Path(tmp))
        os.chdir(tmp)
        try:
            for row in ROWS:
                code, lines = run_row(row)
                said = "<br>".join(f"`{line}`".replace("|", "\\|") for line in lines)
                out.append(f"| {row.what} | {code} | {said} |")
        finally:
            os.chdir(cwd)
    return "\n".join(out)


def readme_table(text: str) -> str:
    """The table between the README's markers."""
    start, end = text.index(BEGIN) + len(BEGIN), text.index(END)
    return text[start:end].strip()


def main(argv: list[str]) -> int:
    made = table()
    if "--write" in argv:
        text = README.read_text(encoding="utf-8")
        start, end = text.index(BEGIN) + len(BEGIN), text.index(END)
        README.write_text(f"{text[:start]}\n{made}\n{text[end:]}", encoding="utf-8")
    else:
        print(made)
    return 0


if __name__ == "__main__":
    os.environ.setdefault("HF_HUB_OFFLINE", "1")
    sys.path.insert(0, str(ROOT))
    sys.exit(main(sys.argv[1:]))
