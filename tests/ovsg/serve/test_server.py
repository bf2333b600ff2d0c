"""``ovsg serve`` over HTTP: the answers of ``ovsg ground --json``, under concurrency and faults."""

from __future__ import annotations

import json
import random
import signal
import socket
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import httpx
import pytest

from ovsg.cli import main
from ovsg.scenes import DEMO_SCENE, SceneFileError, parse_scene
from ovsg.serve.process import ServerProcess
from ovsg.session import GroundOptions, Session

#: (scene index into scene_sources, query, options): English and DSL, every kind of relation, several methods.
REQUESTS = [
    (0, "the cup closest to the sofa", {}),
    (0, "target @ cup; zoro {agent} -- likes [abstract] -- cup", {"top_k": 2}),
    (0, "the mug Zoro likes, right of the espresso machine", {"method": "jaccard"}),
    (0, "the cup in the living room", {"top_k": 3, "spatial_scorer": "rules"}),
    (1, "the mug on the kitchen table", {}),
    (1, "the mug Zoro likes", {"method": "semantic", "top_k": 4}),
    (1, "target @ mug; mug -- right of -- espresso machine", {"frame": "anchor"}),
    (2, "the chair closest to the door", {}),
    (2, "the table near the window", {"top_k": 3}),
    (2, "the largest chair", {"method": "simpson"}),
]
CLIENTS, TOTAL = 16, 400
#: Scores may differ in the 7th decimal between processes: MiniLM's vector for a string moves by ~1e-8
#: with the strings it was batched with, and so with what a process encoded before. All else is exact.
SCORE_TOLERANCE = 1e-6
#: The explanation's distances and likelihoods are rounded to 4 decimals, so such a 1e-8 move can still
#: change their last digit.
ROUNDED_TOLERANCE = 1e-4 + 1e-9


def _close(a: object, b: object) -> bool:
    """Equal structures whose numbers agree within ``ROUNDED_TOLERANCE``."""
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_close(a[k], b[k]) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_close(x, y) for x, y in zip(a, b))
    if isinstance(a, float) and isinstance(b, float):
        return abs(a - b) <= ROUNDED_TOLERANCE
    return a == b


def same_answer(a: dict, b: dict) -> bool:
    """Equal documents, scores within ``SCORE_TOLERANCE``, rounded explanation figures within one last digit."""
    scores_a, scores_b = ([r["score"] for r in doc["results"]] for doc in (a, b))
    unscored_a, unscored_b = ([{**r, "score": 0} for r in doc["results"]] for doc in (a, b))
    close = len(scores_a) == len(scores_b) and all(abs(x - y) <= SCORE_TOLERANCE for x, y in zip(scores_a, scores_b))
    return close and _close({**a, "results": unscored_a}, {**b, "results": unscored_b})


def _body(sources: list[str], scene: int, query: str, options: dict) -> dict:
    name = Path(sources[scene]).stem if sources[scene].endswith(".json") else sources[scene]
    return {"scene": name, "query": query, **options}


@pytest.fixture(scope="module")
def expected(scene_sources: list[str], encoders) -> list[dict]:
    """The one-process answers: the same scenes and queries grounded in this process."""
    session = Session(encoders=encoders)
    for source in scene_sources:
        session.load(source)
    answers = []
    for scene, query, options in REQUESTS:
        body = _body(scene_sources, scene, query, options)
        answers.append(session.ground(body.pop("scene"), body.pop("query"), GroundOptions(**body)))
    return answers


def test_ground_is_the_json_of_ovsg_ground(server: ServerProcess, capsys, encoders) -> None:
    query = "the mug Zoro likes, right of the espresso machine"
    assert main(["ground", "demo", query, "--json", "--top-k", "3", "--method", "jaccard"]) == 0
    cli = json.loads(capsys.readouterr().out)
    answer = httpx.post(f"{server.url}/ground", json={"scene": "demo", "query": query, "top_k": 3, "method": "jaccard"})
    assert answer.status_code == 200 and same_answer(answer.json(), cli)


def test_parse_is_the_json_of_ovsg_parse(server: ServerProcess, capsys) -> None:
    assert main(["parse", "the chair closest to the door", "--json"]) == 0
    answer = httpx.post(f"{server.url}/parse", json={"query": "the chair closest to the door"})
    assert answer.status_code == 200 and answer.json() == json.loads(capsys.readouterr().out)


def test_concurrent_clients_get_their_own_answers(server: ServerProcess, scene_sources: list[str], expected) -> None:
    """Every concurrent answer is the server's own answer to that request asked alone (exactly), and that is
    the one-process answer."""
    alone = [httpx.post(f"{server.url}/ground", json=_body(scene_sources, *r)).json() for r in REQUESTS]
    assert all(same_answer(a, b) for a, b in zip(alone, expected))
    order = [i % len(REQUESTS) for i in range(TOTAL)]
    random.Random(0).shuffle(order)
    batches = [order[c::CLIENTS] for c in range(CLIENTS)]

    def client(batch: list[int]) -> list[tuple[int, int, dict]]:
        with httpx.Client(base_url=server.url, timeout=120) as http:
            return [
                (i, (r := http.post("/ground", json=_body(scene_sources, *REQUESTS[i]))).status_code, r.json())
                for i in batch
            ]

    with ThreadPoolExecutor(CLIENTS) as pool:
        answers = [a for batch in pool.map(client, batches) for a in batch]
    assert len(answers) == TOTAL
    wrong = [(REQUESTS[i][1], status) for i, status, doc in answers if status != 200 or doc != alone[i]]
    assert not wrong, f"{len(wrong)} of {TOTAL} answers differ from the answer asked alone, e.g. {wrong[:3]}"


def test_scenes_are_listed_uploaded_and_deleted(server: ServerProcess) -> None:
    doc = json.loads(DEMO_SCENE.read_text())
    names = [s["name"] for s in httpx.get(f"{server.url}/scenes").json()["scenes"]]
    assert names[0] == "demo" and len(names) == 3
    created = httpx.post(f"{server.url}/scenes", params={"name": "flat-2"}, json=doc)
    assert created.status_code == 201 and created.json()["nodes"] == len(parse_scene(doc).nodes)
    assert httpx.post(f"{server.url}/scenes", params={"name": "flat-2"}, json=doc).status_code == 409
    query = {"scene": "flat-2", "query": "the cup closest to the sofa", "top_k": 1}
    assert httpx.post(f"{server.url}/ground", json=query).json()["results"][0]["id"] == 8
    assert httpx.delete(f"{server.url}/scenes/flat-2").json() == {"deleted": "flat-2"}
    gone = httpx.post(f"{server.url}/ground", json=query)
    assert gone.status_code == 404 and gone.json()["error"]["field"] == "scene"
    assert httpx.delete(f"{server.url}/scenes/flat-2").status_code == 404


def test_malformed_scene_upload_is_refused_as_a_scene_file_would_be(server: ServerProcess) -> None:
    doc = json.loads(DEMO_SCENE.read_text())
    doc["objects"][2]["box"] = {"min": [1, 1, 1], "max": [0, 2, 2]}
    with pytest.raises(SceneFileError) as in_process:
        parse_scene(doc, source="uploaded scene 'bad'")
    answer = httpx.post(f"{server.url}/scenes", params={"name": "bad"}, json=doc)
    assert answer.status_code == 422
    assert answer.json()["error"] == {"field": "body", "message": str(in_process.value)}
    not_json = httpx.post(f"{server.url}/scenes", params={"name": "bad"}, content=b'{"objects": [')
    assert not_json.status_code == 400 and "not valid JSON" in not_json.json()["error"]["message"]
    bad_name = httpx.post(f"{server.url}/scenes", params={"name": "../etc"}, json=doc)
    assert bad_name.status_code == 422 and bad_name.json()["error"]["field"] == "name"
    assert "bad" not in httpx.get(f"{server.url}/health").json()["scenes"]


def test_oversized_upload_is_refused(server: ServerProcess) -> None:
    big = b'{"name": "' + b"x" * 300_000 + b'"}'
    declared = httpx.post(f"{server.url}/scenes", params={"name": "big"}, content=big)
    assert declared.status_code == 413 and declared.json()["error"]["field"] == "body"
    streamed = httpx.post(f"{server.url}/scenes", params={"name": "big"}, content=iter([big[:100_000]] * 3))
    assert streamed.status_code == 413


@pytest.mark.parametrize(
    "body,field,words",
    [
        ({"scene": "demo", "query": "the cup", "top_k": 0}, "top_k", "greater than or equal to 1"),
        ({"scene": "demo", "query": "the cup", "method": "best"}, "method", "choose one of"),
        ({"scene": "demo", "query": "the cup", "colour": "red"}, "colour", "Extra inputs"),
        ({"scene": "demo"}, "query", "Field required"),
        ({"scene": "nowhere", "query": "the cup"}, "scene", "loaded: demo"),
        ({"scene": "demo", "query": "target @ cup; cup -- on"}, "query", "line 2: expected"),
        ({"scene": "demo", "query": "x" * 3000}, "query", "at most 2000"),
    ],
)
def test_bad_requests_get_a_4xx_naming_the_field(server: ServerProcess, body: dict, field: str, words: str) -> None:
    answer = httpx.post(f"{server.url}/ground", json=body)
    assert 400 <= answer.status_code < 500
    assert answer.json()["error"]["field"] == field and words in answer.json()["error"]["message"]


def test_a_client_disconnecting_mid_request_harms_no_one(server: ServerProcess) -> None:
    body = json.dumps({"scene": "demo", "query": "the cup closest to the sofa"}).encode()
    head = f"POST /ground HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: {len(body)}\r\n\r\n"
    for sent in (head.encode() + body[:10], head.encode() + body):  # mid-body, then before reading the answer
        with socket.create_connection(("127.0.0.1", server.port)) as s:
            s.sendall(sent)
    answer = httpx.post(f"{server.url}/ground", json={"scene": "demo", "query": "the cup closest to the sofa"})
    assert answer.status_code == 200 and answer.json()["results"][0]["id"] == 8


def test_bench_measures_every_request(server: ServerProcess) -> None:
    from ovsg.serve.bench import REQUESTS_PER_CLIENT, _measure

    body = json.dumps({"scene": "demo", "query": "the cup closest to the sofa"}).encode()
    row = _measure(server.port, [body], clients=2)
    assert row["clients"] == 2 and row["requests"] == 2 * REQUESTS_PER_CLIENT
    assert 0 < row["p50_ms"] <= row["p95_ms"] and row["queries_per_s"] > 0


def test_the_viewer_page_and_its_figures(server: ServerProcess) -> None:
    page = httpx.get(f"{server.url}/")
    assert page.status_code == 200 and '<form id="ask"' in page.text and "<option>demo</option>" in page.text
    script = httpx.get(f"{server.url}/plotly.min.js")
    assert script.status_code == 200 and "plotly" in script.text[:2000].lower()
    query = {"scene": "demo", "query": "the cup closest to the sofa", "top_k": 2}
    view = httpx.post(f"{server.url}/view", json={**query, "selected": 1}).json()
    assert view["answer"] == httpx.post(f"{server.url}/ground", json=query).json()
    explains = [t["meta"]["explains"] for t in view["figure"]["data"] if "explains" in t.get("meta", {})]
    assert set(explains) == {0, 1}


def test_api_docs_work_offline(server: ServerProcess) -> None:
    docs = httpx.get(f"{server.url}/docs")
    assert docs.status_code == 200 and "/docs-assets/swagger-ui-bundle.js" in docs.text and "cdn" not in docs.text
    assert httpx.get(f"{server.url}/docs-assets/swagger-ui-bundle.js").status_code == 200
    assert "/ground" in httpx.get(f"{server.url}/openapi.json").json()["paths"]


def test_a_restarted_server_answers_the_same(server: ServerProcess) -> None:
    query = {"scene": "demo", "query": "the mug Zoro likes, right of the espresso machine"}
    before = httpx.post(f"{server.url}/ground", json=query).json()
    log = server.stop()
    # uvicorn shuts down cleanly on SIGTERM, then re-raises the signal so that the exit status tells it
    assert server.process.returncode in (0, -signal.SIGTERM) and "Traceback" not in log, log
    server.start()
    assert httpx.post(f"{server.url}/ground", json=query).json() == before


def test_token_and_time_limit() -> None:
    """A token guards every route but /health (and never reaches the log); a slow query gets 504."""
    secret = "s3cret-token-for-the-test"
    guarded = ServerProcess(["demo", "--query-seconds", "0.000001"], extra_env={"OVSG_TOKEN": secret}).start()
    try:
        query = {"scene": "demo", "query": "the cup"}
        assert httpx.post(f"{guarded.url}/ground", json=query).status_code == 401
        wrong = httpx.get(f"{guarded.url}/scenes", headers={"Authorization": "Bearer nope"})
        assert wrong.status_code == 401 and wrong.json()["error"]["field"] == "authorization"
        auth = {"Authorization": f"Bearer {secret}"}
        assert httpx.get(f"{guarded.url}/scenes", headers=auth).status_code == 200
        slow = httpx.post(f"{guarded.url}/ground", json=query, headers=auth)
        assert slow.status_code == 504 and slow.json()["error"]["field"] == "query"
    finally:
        log = guarded.stop()
    assert secret not in log


def test_other_hosts_need_a_token(capsys) -> None:
    assert main(["serve", "demo", "--host", "0.0.0.0"]) == 2
    assert "give a token" in capsys.readouterr().err
