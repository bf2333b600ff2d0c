"""fast_dev_run of every SRP experiment end to end (tiny data), determinism, and a Hydra multirun."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from ovsg.scenes.scannet import default_data_root

ROOT = Path(__file__).resolve().parents[2]
CONFIG_DIR = ROOT / "configs"
#: configs/ is shared with other trainers (gnn_*): the SRP's experiments are srp_*.
EXPERIMENTS = sorted(p.stem for p in (CONFIG_DIR / "experiment").glob("srp_*.yaml"))
HAVE_SCANNET = (default_data_root() / "scannet" / "objects.jsonl.gz").is_file()
#: Without the shared ScanNet data, the small builtin box table stands in.
DATA = [] if HAVE_SCANNET else ["data.box_stats=builtin"]
TINY_CLIP = "ovsg-test-tiny-clip-srp"
TINY_CLIP_CONFIG = {
    "embed_dim": 16,
    "vision_cfg": {"image_size": 32, "layers": 1, "width": 32, "head_width": 16, "patch_size": 16},
    "text_cfg": {"context_length": 77, "vocab_size": 49408, "width": 32, "heads": 2, "layers": 1},
}


def compose_srp(overrides: list[str], tmp_path: Path) -> DictConfig:
    with initialize_config_dir(config_dir=str(CONFIG_DIR), version_base="1.3"):
        cfg = compose(
            "srp",
            overrides=[f"paths.output_dir={tmp_path}", "threads=1", "eval.limit=256", *DATA, *overrides],
            return_hydra_config=True,
        )
    HydraConfig().set_config(cfg)
    return cfg


@pytest.fixture(scope="module")
def tiny_clip(tmp_path_factory: pytest.TempPathFactory) -> list[str]:
    """Overrides that point the CLIP encoder at a tiny random open_clip model saved to a temporary checkpoint."""
    import open_clip
    import torch

    folder = tmp_path_factory.mktemp("clip")
    config = folder / f"{TINY_CLIP}.json"
    config.write_text(json.dumps(TINY_CLIP_CONFIG))
    open_clip.add_model_config(config)
    torch.manual_seed(0)
    checkpoint = folder / "tiny.pt"
    torch.save(open_clip.create_model(TINY_CLIP).state_dict(), checkpoint)
    return [f"encoder.model={TINY_CLIP}", f"encoder.pretrained={checkpoint}", f"encoder.model_config={config}"]


@pytest.mark.parametrize("experiment", EXPERIMENTS)
def test_fast_dev_run(experiment: str, tmp_path: Path, request: pytest.FixtureRequest) -> None:
    from ovsg.spatial.srp_scorer import SRPScorer
    from train.srp import train

    extra = request.getfixturevalue("tiny_clip") if experiment == "srp_clip" else []
    cfg = compose_srp([f"experiment={experiment}", "debug=fdr", *extra], tmp_path)
    metrics = train(cfg)
    assert 0 <= metrics["heldout/acc"] <= 100 and "val/acc" in metrics
    export = Path(cfg.export_path)
    card = json.loads(export.with_suffix(".json").read_text())
    assert card["experiment"] == experiment and card["seed"] == 0
    assert card["text_encoder"]["name"] == ("clip" if experiment == "srp_clip" else "minilm")
    assert {"phrase_table", "data_synth", "versions", "git_sha", "metrics"} <= set(card)
    scorer = SRPScorer(export)  # the export loads back, card checks included
    assert scorer.score("left of", [[0, 0, 0, 1, 1, 1]], [[2, 0, 0, 3, 1, 1]]).shape == (1,)


def test_runs_are_deterministic_for_a_seed(tmp_path: Path) -> None:
    from ovsg.models import load
    from ovsg.models.factory import state_dicts_close
    from train.srp import train

    exports = []
    for run in ("a", "b"):
        cfg = compose_srp(["debug=limit", "trainer.max_epochs=1", "trainer.limit_train_batches=4"], tmp_path / run)
        train(cfg)
        exports.append(load(cfg.export_path))
    assert state_dicts_close(*exports)


def test_missing_clip_checkpoint_fails_clearly(tmp_path: Path) -> None:
    from train.srp import train

    cfg = compose_srp(["experiment=srp_clip", "debug=fdr"], tmp_path)
    with pytest.raises(ValueError, match="encoder.pretrained"):
        train(cfg)


@pytest.mark.slow
def test_multirun_sweep(tmp_path: Path) -> None:
    """The README's sweep: two jobs, each exporting inside its own run folder."""
    env = {**os.environ, "OVSG_REPO_ROOT": str(ROOT)}
    cmd = [
        sys.executable,
        str(ROOT / "train" / "srp.py"),
        "-m",
        "experiment=srp_base",
        "model.hidden=32,64",
        "debug=fdr",
        "eval.limit=128",
        f"hydra.sweep.dir={tmp_path}",
        *DATA,
    ]
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=600, env=env, cwd=ROOT)
    assert out.returncode == 0, out.stderr[-3000:]
    cards = sorted(tmp_path.glob("*/srp_base.json"))
    assert [json.loads(c.read_text())["model"]["hidden"] for c in cards] == [32, 64]
