"""Where the committed exports live inside the installed package.

``ovsg/checkpoints`` is the repository's ``checkpoints/`` folder (a link in the source tree,
copied into wheels as package data), so the default SRP and GNN are found by an editable
install, a wheel and a plain ``pip install`` alike, never through a path outside the package.
"""

from __future__ import annotations

from pathlib import Path

#: ``checkpoints/<task>/<name>.safetensors`` (+ ``<name>.json`` card), as ``ovsg.models.export`` writes them.
PACKAGED_CHECKPOINTS = Path(__file__).resolve().parent / "checkpoints"
