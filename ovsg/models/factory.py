"""Model registry, presets, and the export format (``<name>.safetensors`` + ``<name>.json`` card).

An architecture registers its ``nn.Module`` class in ``MODELS`` under its ``arch`` name;
the class carries its frozen config dataclass as ``config_class``. A preset is a JSON
file in ``ovsg/model_configs/`` with an explicit ``"arch"`` key and config fields.
An export is two files side by side: the weights (``<name>.safetensors``, no pickle) and a
card (``<name>.json``) holding the arch, the full model config and whatever the trainer adds
(encoder ids, phrase-table hash, data version, seed, metrics); ``load`` rebuilds the model
from the card alone. A checkpoint is named by either file or by the path without a suffix.
"""

from __future__ import annotations

import json
import logging
from dataclasses import asdict, fields
from pathlib import Path
from typing import Any

import torch
from torch import nn

from ovsg.registry import Registry, normalise_name

log = logging.getLogger(__name__)

MODELS: Registry[type[nn.Module]] = Registry("model architecture")
# One file per architecture, imported on first use: the GNN needs torch_geometric, the SRP does not.
MODELS.add_lazy("srp", "ovsg.models.srp")
MODELS.add_lazy("gnn", "ovsg.models.gnn")
CONFIG_DIR = Path(__file__).resolve().parent.parent / "model_configs"
#: Version of the export layout; bumped when the card's meaning changes.
FORMAT_VERSION = 1
WEIGHTS_SUFFIX = ".safetensors"
CARD_SUFFIX = ".json"

#: normalised preset name -> (file stem, preset document)
_PRESETS: dict[str, tuple[str, dict[str, Any]]] = {}


def _read_preset(path: Path) -> dict[str, Any]:
    doc = json.loads(path.read_text(encoding="utf-8"))
    if "arch" not in doc:
        raise ValueError(f"model config {path}: missing the 'arch' key (one of: {', '.join(MODELS.names())})")
    return doc


def _rescan_model_configs() -> None:
    for path in sorted(CONFIG_DIR.glob("*.json")):
        _PRESETS[normalise_name(path.stem)] = (path.stem, _read_preset(path))


def add_model_config(path: str | Path) -> str:
    """Register a preset JSON file (named after its stem) without new code; returns the preset name."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"model config {str(path)!r} not found")
    _PRESETS[normalise_name(path.stem)] = (path.stem, _read_preset(path))
    return path.stem


def list_models() -> list[str]:
    """Names of the presets ``create_model`` accepts (the JSON file stems, e.g. ``srp_base``)."""
    return sorted(stem for stem, _ in _PRESETS.values())


def model_config(name: str) -> dict[str, Any]:
    """A copy of a preset: ``{"arch": ..., <config fields>}``."""
    key = normalise_name(name)
    if key not in _PRESETS:
        raise ValueError(f"unknown model {name!r}; choose one of: {', '.join(list_models())}")
    return dict(_PRESETS[key][1])


def build_config(arch: str, values: dict[str, Any]) -> Any:
    """The architecture's config dataclass from plain values; unknown fields fail with the allowed ones."""
    cls = MODELS.get(arch)
    config_class = cls.config_class  # type: ignore[attr-defined]
    allowed = {f.name for f in fields(config_class)}
    unknown = sorted(set(values) - allowed)
    if unknown:
        raise ValueError(f"{arch}: unknown config field(s) {', '.join(unknown)}; allowed: {', '.join(sorted(allowed))}")
    return config_class(**values)


def create_model(name: str, **overrides: Any) -> nn.Module:
    """A freshly initialised model from a preset (``list_models()``), with fields overridden by keyword."""
    values = model_config(name)
    arch = values.pop("arch")
    values.update(overrides)
    return MODELS.get(arch)(build_config(arch, values))


def checkpoint_files(path: str | Path) -> tuple[Path, Path]:
    """(weights, card) of a checkpoint named by its ``.safetensors``, its ``.json`` or the path without suffix."""
    p = Path(path)
    if p.is_dir():
        raise ValueError(
            f"{str(p)!r} is a folder; an ovsg checkpoint is a <name>{WEIGHTS_SUFFIX} file with its "
            f"<name>{CARD_SUFFIX} card beside it (e.g. checkpoints/srp/srp_base{WEIGHTS_SUFFIX})"
        )
    if p.suffix in (WEIGHTS_SUFFIX, CARD_SUFFIX):
        p = p.with_suffix("")
    return p.with_name(p.name + WEIGHTS_SUFFIX), p.with_name(p.name + CARD_SUFFIX)


def export(model: nn.Module, path: str | Path, card: dict[str, Any] | None = None) -> Path:
    """Write ``<name>.safetensors`` and its ``<name>.json`` card (``path`` names either); returns the weights path.

    ``format_version``, ``arch`` and ``model`` (the full config) are taken from the model,
    so they cannot disagree with the weights; ``card`` adds the rest (JSON values only).
    """
    from safetensors.torch import save_model

    arch = getattr(model, "arch", None)
    if arch is None or arch not in MODELS:
        raise ValueError(f"cannot export {type(model).__name__}: not a registered ovsg architecture")
    reserved = {"format_version", "arch", "model"} & set(card or {})
    if reserved:
        raise ValueError(f"the card may not set {', '.join(sorted(reserved))}; export takes them from the model")
    weights, card_file = checkpoint_files(path)
    weights.parent.mkdir(parents=True, exist_ok=True)
    doc = {"format_version": FORMAT_VERSION, "arch": arch, "model": asdict(model.config), **(card or {})}
    text = json.dumps(doc, indent=2, sort_keys=False) + "\n"  # fails early on a non-JSON value
    # one metadata key: safetensors writes the metadata map in a random order each save, so two keys made
    # the same weights two different files (sha256); the arch is the card's
    save_model(model, str(weights), metadata={"format": "pt"})
    card_file.write_text(text, encoding="utf-8")
    weights.chmod(card_file.stat().st_mode & 0o777)  # safetensors writes 0600; the pair is shared alike
    log.info("exported %s to %s", arch, weights)
    return weights


def read_card(path: str | Path, hint: str = "e.g. at the end of `python train/srp.py`") -> dict[str, Any]:
    """The card of a checkpoint, checked for format version and architecture.

    ``hint`` ends the missing-checkpoint message: how the caller's kind of checkpoint is made.
    """
    weights, card_file = checkpoint_files(path)
    if not card_file.is_file() or not weights.is_file():
        raise FileNotFoundError(
            f"{str(path)!r} is not an ovsg checkpoint: it needs {weights.name} and its card {card_file.name} "
            f"side by side (written by ovsg.models.export, {hint})"
        )
    try:
        card = json.loads(card_file.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as err:
        raise ValueError(f"{card_file}: not a JSON card ({err})") from err
    if not isinstance(card, dict):
        raise ValueError(f"{card_file}: a card is a JSON object, got {type(card).__name__}")
    version = card.get("format_version")
    if version != FORMAT_VERSION:
        raise ValueError(f"{card_file}: format_version {version!r}, this ovsg reads {FORMAT_VERSION}")
    if card.get("arch") not in MODELS:
        raise ValueError(f"{card_file}: unknown arch {card.get('arch')!r}; this ovsg knows {', '.join(MODELS.names())}")
    return card


def load(path: str | Path) -> nn.Module:
    """Rebuild an exported model from its card and load its weights strictly (eval mode, CPU).

    The file's header is checked against the card's model first, so a file that is not safetensors
    or holds other shapes fails at once, naming the first tensor that differs.
    """
    from safetensors import SafetensorError
    from safetensors.torch import load_model

    card = read_card(path)
    weights, _ = checkpoint_files(path)
    model = MODELS.get(card["arch"])(build_config(card["arch"], dict(card["model"])))
    stored = weight_shapes(weights)
    for name, tensor in model.state_dict().items():
        if stored.get(name, list(tensor.shape)) != list(tensor.shape):
            raise ValueError(
                f"{weights}: its shapes do not match its card: {name} is {stored[name]} in the file, "
                f"{list(tensor.shape)} for the {card['arch']} model the card describes; export the two together"
            )
    try:
        load_model(model, str(weights), strict=True, device="cpu")
    except (RuntimeError, SafetensorError) as err:
        raise ValueError(f"{weights} does not match the {card['arch']} model its card describes: {err}") from err
    return model.eval()


def weight_shapes(weights: Path) -> dict[str, list[int]]:
    """Tensor name -> shape from a safetensors file's header, read without loading a tensor.

    A safetensors file starts with the header's length (8 bytes, little endian), then the header: JSON.
    """
    size = weights.stat().st_size
    with weights.open("rb") as f:
        length = int.from_bytes(f.read(8), "little")
        header = f.read(length) if 0 < length <= size - 8 else b""
    try:
        doc = json.loads(header.decode("utf-8")) if header else None
    except (UnicodeDecodeError, json.JSONDecodeError):
        doc = None
    if not isinstance(doc, dict) or not all(
        isinstance(v, dict) and "shape" in v for k, v in doc.items() if k != "__metadata__"
    ):
        raise ValueError(
            f"{weights} is not a safetensors file (its header does not read); export the model with "
            "ovsg.models.export (its card beside it)"
        )
    return {k: list(v["shape"]) for k, v in doc.items() if k != "__metadata__"}


def verify_card(card: dict[str, Any], expected: dict[str, Any], where: str | Path) -> None:
    """Raise ``ValueError`` naming both values when a card entry (dotted key) differs from what is expected."""
    for key, want in expected.items():
        have: Any = card
        for part in key.split("."):
            have = have.get(part) if isinstance(have, dict) else None
        if have != want:
            raise ValueError(
                f"checkpoint {where}: {key} is {have!r} in its card but {want!r} here; "
                "use a checkpoint trained with this setting, or retrain (python train/srp.py)"
            )


def state_dicts_close(a: nn.Module, b: nn.Module, atol: float = 0.0) -> bool:
    """Same keys and (all)close tensors; for tests and determinism checks."""
    sa, sb = a.state_dict(), b.state_dict()
    return sa.keys() == sb.keys() and all(torch.allclose(sa[k], sb[k], atol=atol, rtol=0) for k in sa)


_rescan_model_configs()
