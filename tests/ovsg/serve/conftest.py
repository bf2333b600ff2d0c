"""Fixtures: the scenes the server tests load and one server for the module."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path

import pytest

pytest.importorskip("fastapi", reason="the server needs the 'serve' extra (fastapi, uvicorn)")

from ovsg.scenes import DEMO_SCENE, default_data_root  # noqa: E402
from ovsg.serve.process import ServerProcess  # noqa: E402

#: The largest ScanNet scan (132 objects); a scene file stands in where the shared data is absent.
SCANNET_SCENE = "scene0673_04"


@pytest.fixture(scope="session")
def scene_sources(tmp_path_factory: pytest.TempPathFactory) -> list[str]:
    """Three scenes: the demo, a scene file (the demo moved and relabelled), and a ScanNet scan."""
    doc = json.loads(DEMO_SCENE.read_text())
    doc["name"] = "moved demo"
    for obj in doc["objects"]:
        if obj["label"] == "cup":
            obj["label"] = "mug"
        for end in ("min", "max"):
            obj["box"][end][0] += 0.5
    path = tmp_path_factory.mktemp("scenes") / "moved.json"
    path.write_text(json.dumps(doc))
    if (default_data_root() / "scannet" / "objects.jsonl.gz").is_file():
        third = f"scannet:{SCANNET_SCENE}"
    else:
        doc["name"], third = "second demo", str(path.with_name("second.json"))
        Path(third).write_text(json.dumps(doc))
    return ["demo", str(path), third]


@pytest.fixture(scope="module")
def server(scene_sources: list[str]) -> Iterator[ServerProcess]:
    running = ServerProcess([*scene_sources, "--upload-bytes", "200000"], extra_env={"OMP_NUM_THREADS": "1"}).start()
    yield running
    if running.process is not None and running.process.poll() is None:
        running.stop()
