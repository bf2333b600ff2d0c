"""Evaluation commands (``ovsg eval <what>``); each module exposes ``add_arguments`` and ``run``.

Modules import torch and models only inside their functions, so listing them is cheap.
"""

from __future__ import annotations
