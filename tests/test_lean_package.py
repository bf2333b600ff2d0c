"""The inference package stands alone: no training stack on the default path, and a plain install grounds.

Both run ``ovsg`` in a fresh interpreter, as a user would, so nothing the test session
imported can hide a missing module.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
QUERY = "the cup closest to the sofa"
#: The demo scene's cup nearest the sofa (what `ovsg ground demo` answers with the default checkpoints).
EXPECTED_ID = 8
#: Packages only training, sweeps or the learned graph scorer need; the default path must not import them.
TRAINING_STACK = ("lightning", "pytorch_lightning", "hydra", "omegaconf", "wandb", "torch_geometric")
#: Imported by nothing on the default path either (the MiniLM forward pass is ovsg.encoders.bert).
SLOW_TO_IMPORT = ("sentence_transformers", "transformers", "fastapi", "uvicorn", "plotly")

BLOCKER = """
import importlib.abc, sys
BLOCKED = set({blocked!r})
class Refuse(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in BLOCKED:
            raise ImportError(f"blocked by the test: {{name}}")
        return None
sys.meta_path.insert(0, Refuse())
"""
RUN_CLI = "from ovsg.cli import main\nsys.exit(main(sys.argv[1:]))\n"


def _env() -> dict[str, str]:
    return {**os.environ, "HF_HUB_OFFLINE": "1", "OVSG_DATA_ROOT": str(ROOT.parent / "shared" / "data")}


def _ground_json(python: str, cwd: Path, prefix: list[str]) -> dict:
    out = subprocess.run(
        [python, *prefix, "ground", "demo", QUERY, "--json", "--top-k", "1"],
        cwd=cwd,
        env=_env(),
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def test_default_grounding_imports_no_training_stack(tmp_path: Path) -> None:
    """`ovsg ground demo` with the SRP default, with the training stack made unimportable."""
    script = tmp_path / "blocked_ovsg.py"
    script.write_text(BLOCKER.format(blocked=(*TRAINING_STACK, *SLOW_TO_IMPORT)) + RUN_CLI)
    doc = _ground_json(sys.executable, tmp_path, [str(script)])
    assert doc["results"][0]["id"] == EXPECTED_ID
    assert doc["results"][0]["explanation"]["edges"][0]["relation"]


def test_blocker_does_refuse(tmp_path: Path) -> None:
    """The blocker itself works: the learned scorer's architecture needs torch_geometric and is refused."""
    script = tmp_path / "blocked_import.py"
    script.write_text(BLOCKER.format(blocked=("torch_geometric",)) + "from ovsg.models import GNNScorerModel\n")
    out = subprocess.run([sys.executable, str(script)], env=_env(), capture_output=True, text=True, timeout=300)
    assert out.returncode != 0 and "blocked by the test: torch_geometric" in out.stderr


def test_non_editable_install_grounds_with_packaged_checkpoints(tmp_path: Path) -> None:
    """Build a wheel, install it (no editable link) in a new venv, ground from a folder outside the repo."""
    source = tmp_path / "source"  # the build writes build/ and egg-info: keep them out of the repository
    shutil.copytree(ROOT / "ovsg", source / "ovsg", ignore=shutil.ignore_patterns("__pycache__", "checkpoints"))
    shutil.copytree(ROOT / "checkpoints", source / "ovsg" / "checkpoints")
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(ROOT / name, source / name)
    wheels = tmp_path / "wheels"
    pip = [sys.executable, "-m", "pip", "--disable-pip-version-check", "-q"]
    subprocess.run([*pip, "wheel", "--no-deps", "--no-build-isolation", "-w", wheels, source], check=True)
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", venv], check=True)
    python = str(venv / "bin" / "python")
    subprocess.run([*pip, "--python", python, "install", "--no-deps", *wheels.glob("ovsg-*.whl")], check=True)
    # dependencies come from this test's environment through a path entry (its .pth files, and so
    # the editable ovsg, are not read from an added path, only from site-packages itself)
    site = subprocess.run(
        [python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    (Path(site) / "ovsg_test_deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    where = subprocess.run(
        [python, "-c", "import ovsg; print(ovsg.__file__)"], cwd=tmp_path, capture_output=True, text=True, check=True
    ).stdout.strip()
    assert Path(where).is_relative_to(venv), f"ovsg imported from {where}, not the installed wheel"
    doc = _ground_json(str(venv / "bin" / "ovsg"), tmp_path, [])
    assert doc["results"][0]["id"] == EXPECTED_ID


@pytest.mark.parametrize(
    "argv", [["ground", "demo", "target @ cup; cup -- on"], ["ground", "demo", "x", "--method", "nope"]]
)
def test_bad_query_fails_before_anything_loads(argv: list[str]) -> None:
    """A DSL typo or an unknown method is reported without loading encoders, the SRP or spaCy."""
    code = (
        "import sys; from ovsg.cli import main; rc = main(sys.argv[1:]); "
        "print(rc, sorted(m for m in ('torch', 'spacy') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code, *argv], env=_env(), capture_output=True, text=True, timeout=60)
    # main returns 2 for a bad query; argparse exits with 2 for a bad choice before main returns
    assert out.stdout.strip() in ("2 []", "") and out.returncode in (0, 2), out.stdout + out.stderr
    assert "error" in out.stderr
