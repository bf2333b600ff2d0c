"""The LLM parser against a real HTTP server on 127.0.0.1 that speaks the chat-completions protocol."""

from __future__ import annotations

import json
import logging
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import pytest

from ovsg.parsing import LLMConfig, LLMParser, LLMParserError, SceneVocabulary, create_parser
from ovsg.parsing.llm import build_messages, read_answer
from ovsg.query.dsl import DSLError, parse_dsl

KEY = "sk-test-0123456789-secret"
VALID = "Here is the graph:\n```\ntarget @ cup {object}\ncup {object} -- on [spatial] -- shelf {object}\n```"
EXPECTED = parse_dsl("target @ cup; cup -- on -- shelf")


@dataclass
class Reply:
    content: str | None = VALID  # None: an answer that is not chat-completions JSON
    status: int = 200
    delay_s: float = 0.0


@dataclass
class FakeLLM:
    """Answers POST /v1/chat/completions with the scripted replies, in order (the last one repeats)."""

    url: str
    replies: list[Reply] = field(default_factory=lambda: [Reply()])
    requests: list[dict] = field(default_factory=list)

    def next_reply(self) -> Reply:
        return self.replies.pop(0) if len(self.replies) > 1 else self.replies[0]


@pytest.fixture
def llm(monkeypatch: pytest.MonkeyPatch) -> Iterator[FakeLLM]:
    monkeypatch.setenv("NO_PROXY", "127.0.0.1,localhost")
    monkeypatch.setenv("no_proxy", "127.0.0.1,localhost")
    monkeypatch.setenv("OPENAI_API_KEY", KEY)
    fake: FakeLLM

    class Handler(BaseHTTPRequestHandler):
        def do_POST(self) -> None:  # noqa: N802 (http.server's name)
            body = self.rfile.read(int(self.headers["Content-Length"]))
            fake.requests.append({"path": self.path, "headers": dict(self.headers), "body": json.loads(body)})
            reply = fake.next_reply()
            time.sleep(reply.delay_s)
            if self.path != "/v1/chat/completions":
                reply = Reply("no such route", 404)
            if reply.status != 200:
                payload = json.dumps({"error": {"message": reply.content}}).encode()
            elif reply.content is None:
                payload = b"<html>not json</html>"
            else:
                payload = json.dumps(
                    {"choices": [{"message": {"role": "assistant", "content": reply.content}}]}
                ).encode()
            try:
                self.send_response(reply.status)
                self.send_header("Content-Type", "application/json")
                self.send_header("Content-Length", str(len(payload)))
                self.end_headers()
                self.wfile.write(payload)
            except (BrokenPipeError, ConnectionResetError):  # the client gave up (timeout test)
                pass

        def log_message(self, *args: object) -> None:
            pass

    server = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
    server.daemon_threads = True
    fake = FakeLLM(f"http://127.0.0.1:{server.server_address[1]}/v1")
    thread = threading.Thread(target=server.serve_forever, kwargs={"poll_interval": 0.05}, daemon=True)
    thread.start()
    yield fake
    server.shutdown()
    server.server_close()


def parser_for(fake: FakeLLM, **options: object) -> LLMParser:
    config = LLMConfig(base_url=fake.url, model="test-model", timeout_s=2.0, retry_backoff_s=0.0, **options)
    return LLMParser(config)


def test_valid_answer_is_parsed_and_the_request_is_chat_completions(llm: FakeLLM) -> None:
    assert parser_for(llm).parse("the cup on the shelf") == EXPECTED
    (request,) = llm.requests
    assert request["path"] == "/v1/chat/completions"
    body = request["body"]
    assert body["model"] == "test-model"
    assert body["messages"][0]["role"] == "system" and body["messages"][-1] == {
        "role": "user",
        "content": "the cup on the shelf",
    }
    assert sum(m["role"] == "assistant" for m in body["messages"]) >= 8  # the few-shot examples


def test_api_key_is_sent_as_bearer_and_never_logged(llm: FakeLLM, caplog: pytest.LogCaptureFixture) -> None:
    llm.replies = [Reply("nonsense"), Reply(KEY, status=500)]
    parser = parser_for(llm, retries=1)
    with caplog.at_level(logging.DEBUG), pytest.raises(LLMParserError) as err:
        parser.parse("the cup on the shelf")
    assert llm.requests[0]["headers"]["Authorization"] == f"Bearer {KEY}"
    assert KEY not in str(err.value) and KEY not in caplog.text
    assert "***" in str(err.value)  # the server echoed the key: it is blanked out
    assert KEY not in repr(parser) + repr(parser.config)


def test_no_key_sends_no_authorization(llm: FakeLLM, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("OPENAI_API_KEY")
    assert parser_for(llm).parse("the cup on the shelf") == EXPECTED
    assert "Authorization" not in llm.requests[0]["headers"]


def test_invalid_dsl_then_valid_is_retried_with_the_error(llm: FakeLLM) -> None:
    llm.replies = [Reply("The cup is on the shelf."), Reply(VALID)]
    assert parser_for(llm, retries=1).parse("the cup on the shelf") == EXPECTED
    assert len(llm.requests) == 2
    feedback = llm.requests[1]["body"]["messages"][-1]["content"]
    assert "not valid" in feedback and "target @" in feedback


def test_always_invalid_gives_a_clear_error(llm: FakeLLM) -> None:
    llm.replies = [Reply("target @ cup\ncup -- on table")]
    with pytest.raises(LLMParserError, match=r"in 3 attempt\(s\): the model's answer is not valid DSL"):
        parser_for(llm, retries=2).parse("the cup on the shelf")
    assert len(llm.requests) == 3


def test_fallback_to_offline_parser(llm: FakeLLM, caplog: pytest.LogCaptureFixture) -> None:
    llm.replies = [Reply("I cannot help with that.")]
    with caplog.at_level(logging.WARNING, logger="ovsg.parsing.llm"):
        got = parser_for(llm, retries=0, fallback_to_offline=True).parse("the mug Zoro likes")
    assert got == parse_dsl("target @ mug; zoro {agent} -- like [abstract] -- mug")
    assert "offline parser instead" in caplog.text


def test_timeout_is_honoured(llm: FakeLLM) -> None:
    llm.replies = [Reply(delay_s=1.5)]
    parser = LLMParser(LLMConfig(base_url=llm.url, model="m", timeout_s=0.3, retries=0))
    start = time.perf_counter()
    with pytest.raises(LLMParserError, match=r"no answer from .* within 0.3 s"):
        parser.parse("the cup on the shelf")
    assert time.perf_counter() - start < 1.2


def test_http_500_then_success_is_retried(llm: FakeLLM) -> None:
    llm.replies = [Reply("overloaded", status=500), Reply(VALID)]
    assert parser_for(llm, retries=1).parse("the cup on the shelf") == EXPECTED
    assert len(llm.requests) == 2


def test_non_json_answer_is_retried(llm: FakeLLM) -> None:
    llm.replies = [Reply(None), Reply(VALID)]
    assert parser_for(llm, retries=1).parse("the cup on the shelf") == EXPECTED


def test_http_401_is_not_retried_and_names_the_key_variable(llm: FakeLLM) -> None:
    llm.replies = [Reply("bad key", status=401)]
    with pytest.raises(LLMParserError, match=r"HTTP 401 .*check \$OPENAI_API_KEY"):
        parser_for(llm, retries=3).parse("the cup on the shelf")
    assert len(llm.requests) == 1


def test_unreachable_endpoint_is_a_clear_error() -> None:
    parser = LLMParser(LLMConfig(base_url="http://127.0.0.1:9/v1", model="m", timeout_s=1.0, retries=0))
    with pytest.raises(LLMParserError, match=r"cannot reach http://127.0.0.1:9/v1/chat/completions"):
        parser.parse("the cup on the shelf")


def test_endpoint_and_model_come_from_the_environment(llm: FakeLLM, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("OVSG_LLM_BASE_URL", llm.url + "/")
    monkeypatch.setenv("OVSG_LLM_MODEL", "env-model")
    parser = create_parser("llm", config=LLMConfig(retry_backoff_s=0.0))
    assert parser.parse("the cup on the shelf") == EXPECTED
    assert llm.requests[0]["body"]["model"] == "env-model"


def test_missing_endpoint_or_model(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("OVSG_LLM_BASE_URL", raising=False)
    monkeypatch.delenv("OVSG_LLM_MODEL", raising=False)
    with pytest.raises(ValueError, match=r"needs an endpoint: set \$OVSG_LLM_BASE_URL"):
        LLMParser().parse("the cup")
    with pytest.raises(ValueError, match=r"needs a model name: set \$OVSG_LLM_MODEL"):
        LLMParser(LLMConfig(base_url="http://127.0.0.1:1/v1")).parse("the cup")
    with pytest.raises(ValueError, match="timeout_s must be > 0"):
        LLMConfig(timeout_s=0)


def test_prompt_lists_the_scene_names() -> None:
    vocab = SceneVocabulary(agents=frozenset({"zoro"}), regions=frozenset({"kitchen"}))
    system = build_messages("the mug", vocab)[0]["content"]
    assert "agents: zoro" in system and "regions: kitchen" in system


def test_read_answer_rejects_unreadable_superlatives() -> None:
    assert read_answer("target @ chair\nchair -- closest to [superlative] -- door").edges
    with pytest.raises(DSLError, match="names no superlative"):
        read_answer("target @ chair\nchair -- best [superlative]")
    with pytest.raises(DSLError, match="no 'target @"):
        read_answer("chair -- near -- door")
