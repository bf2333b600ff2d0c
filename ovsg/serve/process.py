"""``ovsg serve`` in a child process on a free localhost port: for ``ovsg bench --serve`` and the tests."""

from __future__ import annotations

import http.client
import os
import socket
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import ovsg

#: Seconds to wait for a starting server's /health (it loads torch, the encoders and its scenes first).
START_SECONDS = 180.0


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@dataclass
class ServerProcess:
    """``ovsg serve ARGS --port PORT``; ``start`` returns once ``/health`` answers.

    The child runs the ``ovsg`` this process imported (its folder first on ``PYTHONPATH``), with this
    environment less ``$OVSG_TOKEN`` (a localhost server needs none), plus ``extra_env``.
    """

    args: list[str]
    port: int = field(default_factory=free_port)
    extra_env: dict[str, str] = field(default_factory=dict)
    process: subprocess.Popen[str] | None = None

    def env(self) -> dict[str, str]:
        env = {k: v for k, v in os.environ.items() if k != "OVSG_TOKEN"}
        env["PYTHONPATH"] = os.pathsep.join([str(Path(ovsg.__file__).resolve().parents[1]), env.get("PYTHONPATH", "")])
        return {**env, "HF_HUB_OFFLINE": "1", **self.extra_env}

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    def start(self) -> ServerProcess:
        cmd = [sys.executable, "-m", "ovsg.cli", "serve", *self.args, "--port", str(self.port)]
        self.process = subprocess.Popen(
            cmd, env=self.env(), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True
        )
        deadline = time.monotonic() + START_SECONDS
        while time.monotonic() < deadline:
            if self.process.poll() is not None:
                raise RuntimeError(f"ovsg serve exited with {self.process.returncode}: {self.process.stderr.read()}")
            if self._healthy():
                return self
            time.sleep(0.2)
        self.stop()
        raise RuntimeError(f"ovsg serve did not answer /health within {START_SECONDS:g} s")

    def stop(self) -> str:
        """Stop it as a supervisor would (SIGTERM, then SIGKILL after 30 s); what it wrote to stderr."""
        if self.process is None:
            return ""
        self.process.terminate()
        try:
            _, err = self.process.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            self.process.kill()
            _, err = self.process.communicate()
        return err

    def _healthy(self) -> bool:
        connection = http.client.HTTPConnection("127.0.0.1", self.port, timeout=1)
        try:
            connection.request("GET", "/health")
            return connection.getresponse().status == 200
        except OSError:
            return False
        finally:
            connection.close()
