"""The command line as a user drives it: JSON shape, readable output, one-line errors with exit code 2."""

from __future__ import annotations

import json
import re
import subprocess
import sys

import pytest

from ovsg.cli import main

QUERY = "target @ cup; zoro {agent} -- likes [abstract] -- cup"


def test_ground_json(capsys, encoders):
    assert main(["ground", "demo", QUERY, "--dsl", "--json", "--top-k", "2"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["query"] == QUERY
    assert doc["method"] == "likelihood"
    assert doc["graph"].splitlines()[0] == "target @ cup {object}"
    assert [r["id"] for r in doc["results"]][:1] == [3]
    first = doc["results"][0]
    assert set(first) == {"id", "type", "label", "score", "tied", "box", "explanation"}
    assert first["box"]["min"] == [2.3, 2.05, 0.75]
    assert doc["results"][0]["score"] >= doc["results"][1]["score"]


@pytest.mark.parametrize("method", ["likelihood", "jaccard", "simpson", "semantic"])
def test_every_method_runs(capsys, encoders, method):
    assert main(["ground", "demo", "target @ cup; cup -- on -- shelf", "--method", method, "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["method"] == method


def test_ground_text_output_explains_matches(capsys, encoders):
    assert main(["ground", "demo", QUERY]) == 0
    out = capsys.readouterr().out
    assert "1. cup (id 3)" in out
    assert "Zoro (id zoro) via likes" in out


def test_show_summarises_the_scene(capsys, encoders):
    assert main(["show", "demo"]) == 0
    out = capsys.readouterr().out
    assert "cup x4" in out
    assert "Zoro --likes [abstract]--> cup (3)" in out


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "ovsg.cli", *args], capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize(
    "args,message",
    [
        (["ground", "demo", "cup -- on table", "--dsl"], "line 1: expected"),
        (["ground", "demo", "asdf qwer"], "asdf"),
        (["ground", "no/such/scene.json", QUERY], "does not exist"),
        (["ground", "scannet:scene9999_99", QUERY, "--data-root", "/nonexistent"], "objects.jsonl.gz"),
        (["ground", "demo", "target @ cup; cup -- on -- shelf", "--spatial-scorer", "nope"], "invalid choice: 'nope'"),
        (["ground", "demo", "target @ cup; cup -- on -- shelf", "--method", "nope"], "invalid choice: 'nope'"),
    ],
)
def test_errors_are_one_line_with_exit_code_2(args, message):
    proc = _run(*args)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    # "ovsg: error: ..." from ovsg, "ovsg ground: error: ..." from argparse (a bad choice, after the usage line)
    lines = [line for line in proc.stderr.splitlines() if re.match(r"ovsg( \w+)?: error:", line)]
    assert len(lines) == 1 and message in lines[0]


def test_malformed_scene_file_is_named(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"objects": [{"id": 1, "label": "cup", "box": {"min": [0, 0, 0], "max": [1, NaN, 1]}}]}')
    proc = _run("show", str(bad))
    assert proc.returncode == 2
    assert "bad.json" in proc.stderr and "NaN" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_importing_ovsg_does_not_pull_training_stack():
    code = (
        "import sys, ovsg, ovsg.cli, ovsg.bench, ovsg.scenes, ovsg.grounding.engine\n"
        "bad = [m for m in ('lightning', 'hydra', 'wandb', 'torch', 'train', 'data_synth') if m in sys.modules]\n"
        "print(','.join(bad))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
    assert out == ""


def test_show_needs_no_encoders():
    code = "import sys; from ovsg.cli import main; main(['show', 'demo']); print('torch' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip().endswith("False")


def test_trailing_separator_in_a_relation_is_an_error():
    proc = _run("ground", "demo", "target @ cup; cup -- right of -- espresso machine --")
    assert proc.returncode == 2 and "line 2: expected" in proc.stderr


def test_parse_json_reports_what_was_not_read(capsys):
    assert main(["parse", "the lamp by the bed that glimmers", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["graph"].splitlines()[0] == "target @ lamp {object}"
    assert doc["unread"] == ["word 'glimmers'"]


def test_ground_json_has_an_empty_unread_list_for_dsl(capsys, encoders):
    assert main(["ground", "demo", QUERY, "--json", "--top-k", "1"]) == 0
    assert json.loads(capsys.readouterr().out)["unread"] == []
