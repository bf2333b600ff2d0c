"""fast_dev_run of every SRP experiment end to end (tiny data), its card's recipe, determinism, a Hydra multirun."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from omegaconf import DictConfig, OmegaConf

from ovsg.scenes.scannet import default_data_root
from train.run import CONFIG_DIR, ROOT, compose, training_config_from_card

EXPERIMENTS = sorted(p.stem for p in (CONFIG_DIR / "srp" / "experiment").glob("*.yaml"))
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
    return compose("srp", [f"paths.output_dir={tmp_path}", "threads=1", "eval.limit=256", *DATA, *overrides])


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
    assert {"phrase_table", "data_synth", "evaluation", "recipe", "versions", "git_sha", "metrics"} <= set(card)
    assert card["training"]["optim"] == OmegaConf.to_container(cfg.optim)
    assert card["training"]["loss"] == OmegaConf.to_container(cfg.loss)
    assert card["data_synth"]["augment"]["fillers"] is False  # the debug config's
    scorer = SRPScorer(export)  # the export loads back, card checks included
    assert scorer.score("left of", [[0, 0, 0, 1, 1, 1]], [[2, 0, 0, 3, 1, 1]]).shape == (1,)
    rebuilt = training_config_from_card(card)  # the card alone rebuilds the run's config
    assert OmegaConf.to_container(rebuilt) == OmegaConf.to_container(cfg)


def test_a_card_whose_configs_changed_is_refused(tmp_path: Path) -> None:
    from train.run import recipe

    card = {"recipe": recipe(compose_srp([], tmp_path)), "git_sha": "0123abc"}
    card["recipe"]["config"]["optim"]["lr"] = 0.1
    with pytest.raises(ValueError, match=r"configs have changed since this card was written \(optim.lr\).*0123abc"):
        training_config_from_card(card)
    with pytest.raises(ValueError, match="no recipe"):
        training_config_from_card({"git_sha": "0123abc"})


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


def test_multirun_sweep(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The README's sweep through the command line's own entry (``main``): two jobs, each exporting inside
    its own run folder, each card recording its job's override."""
    from train.srp import main

    argv = ["-m", "experiment=srp_base_v2", "model.hidden=32,64", "debug=fdr", "eval.limit=128", *DATA]
    monkeypatch.setattr(sys, "argv", ["srp.py", *argv, f"hydra.sweep.dir={tmp_path}"])
    main()
    docs = [json.loads(c.read_text()) for c in sorted(tmp_path.glob("*/srp_base_v2.json"))]
    assert [d["model"]["hidden"] for d in docs] == [32, 64]
    assert [d["recipe"]["overrides"][1] for d in docs] == ["model.hidden=32", "model.hidden=64"]


def test_the_script_runs_from_any_folder(tmp_path: Path) -> None:
    """``python train/srp.py`` as the README runs it, from another folder and with no PYTHONPATH: it composes."""
    env = {k: v for k, v in os.environ.items() if k not in ("OVSG_REPO_ROOT", "PYTHONPATH")}
    cmd = [sys.executable, str(ROOT / "train" / "srp.py"), "--cfg", "job", "--resolve", "experiment=srp_clip"]
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=300, env=env, cwd=tmp_path)
    assert out.returncode == 0, out.stderr[-3000:]
    assert "name: srp_clip" in out.stdout and f"root_dir: {ROOT}" in out.stdout
