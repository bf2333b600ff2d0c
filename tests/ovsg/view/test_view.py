"""The viewer: relations read from any explanation, one figure per answer, an offline page, a PNG, a browser."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

pytest.importorskip("plotly", reason="the viewer needs the 'view' extra (plotly)")

from ovsg.cli import main  # noqa: E402
from ovsg.scenes import DEMO_SCENE, load_scene_file  # noqa: E402
from ovsg.session import GroundOptions, Session  # noqa: E402
from ovsg.view.figure import answer_figure, relations_of  # noqa: E402

QUERY = "the mug Zoro likes, right of the espresso machine"
#: Debian's package name; the test skips where it is absent (.ci/run installs it).
CHROMIUM = shutil.which("chromium")


def test_relations_are_read_from_nested_explanations() -> None:
    """A query tree's anchors carry relations of their own: each is drawn from its anchor."""
    explanation = {
        "target": {"query": "cup {object}", "node_likelihood": 1.0},
        "edges": [
            {
                "query": "cup -- on -- table",
                "matched": {"id": 2, "type": "object", "label": "table"},
                "relation": "pose pair",
                "node_likelihood": 0.5,
                "edge_likelihood": 0.25,
                "children": [{"query": "table -- near -- door", "matched": {"id": 5}, "edge_likelihood": 0.9}],
            },
            {"query": "cup -- near -- lamp", "matched": None},
            {"query": "cup -- between -- a & b", "matched": {"id": 3}, "matched2": {"id": "4"}},
        ],
    }
    found = [(r.source, r.anchors) for r in relations_of(explanation, "1")]
    assert found == [("1", ("2",)), ("2", ("5",)), ("1", ("3", "4"))]
    assert next(relations_of(explanation, "1")).caption == "cup -- on -- table: pose pair, node 0.500, edge 0.250"


@pytest.fixture(scope="module")
def demo_answer(encoders) -> dict:
    session = Session(encoders=encoders)
    session.load("demo")
    return session.ground("demo", QUERY, GroundOptions(top_k=3))


def test_figure_explains_one_result_at_a_time(demo_answer: dict) -> None:
    spec = load_scene_file(DEMO_SCENE)
    figure = answer_figure(spec, demo_answer, selected=1)
    ranks = [t.meta["rank"] for t in figure.data if t.meta and "rank" in t.meta]
    assert ranks == [0, 1, 2]
    explained = {t.meta["explains"] for t in figure.data if t.meta and "explains" in t.meta}
    assert explained == {0, 1, 2}
    assert all(t.visible == (t.meta["explains"] == 1) for t in figure.data if t.meta and "explains" in t.meta)
    scores = next(t for t in figure.data if t.meta and t.meta.get("part") == "scores" and t.meta["explains"] == 0)
    edges = demo_answer["results"][0]["explanation"]["edges"]
    assert [c.split(":")[0] for c in scores.hovertext] == [e["query"] for e in edges]
    assert f"edge {edges[0]['edge_likelihood']:.3f}" in scores.hovertext[0]
    agents = next(t for t in figure.data if t.name == "agents")
    assert set(agents.text) == {"Zoro", "Nami", "Luffy"}


def test_view_writes_an_offline_page_and_a_png(tmp_path: Path, capsys, encoders) -> None:
    page, png = tmp_path / "view.html", tmp_path / "view.png"
    assert main(["view", "demo", QUERY, "-o", str(page), "--png", str(png), "--top-k", "3"]) == 0
    html = page.read_text()
    assert not re.search(r"<script[^>]+src=", html) and "https://" not in html.split("<script>", 2)[1][:200]
    assert '"graph": "target @ mug {object}' in html or "target @ mug {object}" in html
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_bad_selection_is_one_line_error(capsys) -> None:
    assert main(["view", "demo", QUERY, "--selected", "9", "--top-k", "3"]) == 2
    assert "--selected must be a rank from 1 to --top-k" in capsys.readouterr().err


@pytest.mark.browser
@pytest.mark.skipif(CHROMIUM is None, reason="headless Chromium not found (Debian: apt-get install chromium)")
def test_page_renders_in_headless_chromium(tmp_path: Path, encoders) -> None:
    page, shot = tmp_path / "view.html", tmp_path / "shot.png"
    assert main(["view", "demo", QUERY, "-o", str(page), "--top-k", "3"]) == 0
    flags = [
        "--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader", "--use-angle=swiftshader",
        "--window-size=1280,800", "--virtual-time-budget=20000", f"--user-data-dir={tmp_path / 'profile'}",
    ]  # fmt: skip
    dom = subprocess.run([CHROMIUM, *flags, "--dump-dom", page.as_uri()], capture_output=True, text=True, timeout=180)
    assert "js-plotly-plot" in dom.stdout, dom.stderr[-2000:]
    assert re.search(r"<li[^>]*class=\"selected\"[^>]*>cup \(id 3, object\)", dom.stdout)
    # the node likelihood of the exactly named agent, read against the scene's other agents
    assert re.search(r"zoro \{agent\} -- like \[abstract\] -- mug \{object\}: likes, node 0\.99\d", dom.stdout)
    assert "<canvas" in dom.stdout  # the 3D scene was drawn with WebGL
    subprocess.run([CHROMIUM, *flags, f"--screenshot={shot}", page.as_uri()], capture_output=True, timeout=180)
    from matplotlib.image import imread

    pixels = imread(shot)[:, 400:, :3]  # the plot, right of the side panel
    rank_one = (abs(pixels[..., 0] - 0xE4 / 255) < 0.08) & (pixels[..., 1] < 0.25) & (pixels[..., 2] < 0.25)
    assert pixels.std() > 0.05 and rank_one.sum() > 20, "the screenshot shows no scene or no rank-1 box"
