"""Serve grounding over HTTP: scenes loaded once, encoders warm (FastAPI + uvicorn, the serve extra).

``ovsg serve [SCENE ...]``: arguments and start-up; FastAPI and uvicorn are imported only when it runs.
"""

from __future__ import annotations

import argparse
import ipaddress
import os
import sys

from ovsg.encoders.instance_options import add_instance_encoder_arguments, encoder_config
from ovsg.scenes import SCENE_HELP
from ovsg.serve.limits import ServerLimits

#: Where the token comes from when ``--token`` is not given (an environment variable keeps it out of `ps`).
TOKEN_VARIABLE = "OVSG_TOKEN"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("scenes", nargs="*", metavar="SCENE", help=f"scenes to load, each a {SCENE_HELP}")
    p.add_argument("--host", default="127.0.0.1", help="address to bind (default: localhost only)")
    p.add_argument("--port", type=int, default=8000)
    p.add_argument("--token", default=None, help=f"bearer token clients must send (default: ${TOKEN_VARIABLE})")
    p.add_argument("--data-root", default=None, help="folder holding scannet/ (for scannet:<id>)")
    p.add_argument("--query-seconds", type=float, default=ServerLimits.query_seconds, help="per-query time limit")
    p.add_argument("--upload-bytes", type=int, default=ServerLimits.upload_bytes, help="largest scene upload")
    add_instance_encoder_arguments(p)


def is_loopback(host: str) -> bool:
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def run(args: argparse.Namespace) -> int:
    token = args.token or os.environ.get(TOKEN_VARIABLE) or None
    if not is_loopback(args.host) and token is None:
        raise ValueError(
            f"--host {args.host} is reachable from other machines: give a token with --token or ${TOKEN_VARIABLE} "
            "(clients send 'Authorization: Bearer <token>')"
        )
    if not 0 <= args.port <= 65535:
        raise ValueError(f"--port must be 0-65535, got {args.port}")
    encoders = encoder_config(args)
    try:
        import uvicorn
    except ImportError:
        raise ValueError("ovsg serve needs the 'serve' extra: pip install 'ovsg[serve]'") from None
    from ovsg.encoders.encoder_set import EncoderSet
    from ovsg.serve.app import create_app
    from ovsg.session import Session
    from ovsg.view.page import server_page

    session = Session(encoders=EncoderSet.from_config(encoders), data_root=args.data_root)
    for source in args.scenes:
        session.load(source)
    session.warm()
    app = create_app(session, token, ServerLimits(args.query_seconds, args.upload_bytes), page=server_page)
    names = ", ".join(session.scenes) or "none yet (POST /scenes)"
    print(f"ovsg: serving scenes {names} at http://{args.host}:{args.port} (API docs at /docs)", file=sys.stderr)
    uvicorn.run(app, host=args.host, port=args.port, log_level="warning", access_log=False)
    return 0
