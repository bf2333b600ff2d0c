"""A user sees no warning they cannot act on: ``ovsg ground`` with the learned scorer (torch_geometric) prints none."""

from __future__ import annotations

import subprocess
import sys


def test_ground_with_every_stack_prints_no_warning() -> None:
    out = subprocess.run(
        [sys.executable, "-W", "default", "-m", "ovsg.cli", "ground", "demo", "the cup Zoro likes", "--method", "gnn"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode == 0, out.stderr
    assert "Warning" not in out.stderr, out.stderr
