"""The command-line flags that choose the instance-feature encoder: ``--encoder clip --clip-checkpoint PATH``.

``ovsg ground``, batch mode and ``ovsg serve`` build their ``EncoderConfig`` here, so the three
read the flags one way. The flags are checked (and the checkpoint's existence) before any
encoder loads.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ovsg.encoders.encoder_set import EncoderConfig

#: The open_clip architecture ``--clip-model`` names by default (512-d features).
DEFAULT_CLIP_MODEL = "ViT-B-32"


def add_instance_encoder_arguments(parser: argparse.ArgumentParser) -> None:
    """``--encoder``, ``--clip-model``, ``--clip-checkpoint``, ``--clip-config``."""
    group = parser.add_argument_group("instance features (CLIP-aligned 'feature' of scene objects)")
    group.add_argument(
        "--encoder",
        default=None,
        choices=("clip",),
        help="read query names against the objects' instance features with this image-text encoder "
        "(default: match every object by its label)",
    )
    group.add_argument(
        "--clip-model",
        default=None,
        metavar="NAME",
        help=f"open_clip architecture the features were made with (default: {DEFAULT_CLIP_MODEL}; e.g. ViT-H-14)",
    )
    group.add_argument(
        "--clip-checkpoint",
        default=None,
        metavar="PATH",
        help="the open_clip weights: a local checkpoint file (.pt, .bin, .safetensors) or an open_clip tag",
    )
    group.add_argument(
        "--clip-config",
        default=None,
        metavar="JSON",
        help="an open_clip model-config JSON named after --clip-model, for an architecture open_clip lacks",
    )


def encoder_config(args: argparse.Namespace) -> EncoderConfig:
    """The ``EncoderConfig`` of the flags; a flag that cannot work fails here, before anything loads."""
    encoder = getattr(args, "encoder", None)
    clip_flags = {
        name: getattr(args, name.replace("-", "_"), None) for name in ("clip-model", "clip-checkpoint", "clip-config")
    }
    if encoder is None:
        given = [f"--{name}" for name, value in clip_flags.items() if value is not None]
        if given:
            raise ValueError(f"{given[0]} is read only with --encoder clip; add --encoder clip")
        return EncoderConfig()
    checkpoint = clip_flags["clip-checkpoint"]
    if checkpoint is None:
        raise ValueError(
            "--encoder clip needs --clip-checkpoint PATH: no CLIP weights ship with ovsg (README, 'CLIP features')"
        )
    looks_like_file = Path(checkpoint).suffix in (".pt", ".pth", ".bin", ".safetensors") or "/" in checkpoint
    if looks_like_file and not Path(checkpoint).is_file():
        raise FileNotFoundError(f"--clip-checkpoint {checkpoint!r} does not exist")
    options = {"model": clip_flags["clip-model"] or DEFAULT_CLIP_MODEL, "pretrained": checkpoint}
    if clip_flags["clip-config"] is not None:
        options["model_config"] = clip_flags["clip-config"]
    return EncoderConfig(feature=encoder, feature_options=options)
