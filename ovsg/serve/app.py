"""The grounding server: a FastAPI app over one warm ``Session``.

Every answer to a bad request is a 4xx JSON body ``{"error": {"field": ..., "message": ...}}``;
a bug answers 500 with the same shape and no traceback (the traceback goes to the server's log).
Work that touches the session runs on one worker thread, in arrival order, so the event loop
keeps answering (health, scene lists, timeouts) while a query runs.
"""

from __future__ import annotations

import asyncio
import hmac
import json
import logging
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any, TypeVar

import swagger_ui_bundle
from fastapi import Depends, FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.openapi.docs import get_swagger_ui_html
from fastapi.responses import FileResponse, HTMLResponse, JSONResponse, Response
from starlette.exceptions import HTTPException as StarletteHTTPException
from starlette.requests import ClientDisconnect

from ovsg import __version__
from ovsg.grounding.engine import GroundingError
from ovsg.scenes import SceneFileError, decode_json, parse_scene
from ovsg.serve.limits import ServerLimits
from ovsg.serve.schemas import GroundRequest, ParseRequest, ViewRequest
from ovsg.session import Session, UnknownSceneError, scene_name

log = logging.getLogger(__name__)
T = TypeVar("T")
DOCS_ASSETS = "/docs-assets"
SWAGGER_FILES = ("swagger-ui-bundle.js", "swagger-ui.css", "favicon-32x32.png")


class ApiError(Exception):
    """A request the server refuses: HTTP status, the field at fault (None: the request as a whole), why."""

    def __init__(self, status: int, field: str | None, message: str) -> None:
        super().__init__(message)
        self.status, self.field, self.message = status, field, message


def error_body(field: str | None, message: str) -> dict[str, Any]:
    return {"error": {"field": field, "message": message}}


def create_app(
    session: Session,
    token: str | None = None,
    limits: ServerLimits | None = None,
    page: Callable[[Session, bool], str] | None = None,
) -> FastAPI:
    """The app. ``token``: when set, every route but ``/``, ``/health`` and the page's script needs
    ``Authorization: Bearer <token>``. ``page(session, needs_token)`` renders ``/``."""
    limits = limits or ServerLimits()
    # the Swagger page's script and style come from the swagger-ui-bundle wheel, not FastAPI's default CDN
    app = FastAPI(title="ovsg", version=__version__, description="Ground queries in 3D scene graphs.", docs_url=None)
    worker = ThreadPoolExecutor(max_workers=1, thread_name_prefix="ovsg-session")
    app.router.on_shutdown.append(lambda: worker.shutdown(wait=False, cancel_futures=True))

    async def run(fn: Callable[[], T], seconds: float | None) -> T:
        future = asyncio.get_running_loop().run_in_executor(worker, fn)
        try:
            return await asyncio.wait_for(future, seconds)
        except TimeoutError:
            raise ApiError(504, "query", f"the query took longer than this server's limit of {seconds:g} s") from None

    def authorised(request: Request) -> None:
        if token is None:
            return
        given = request.headers.get("authorization", "")
        scheme, _, value = given.partition(" ")
        if scheme.lower() != "bearer" or not hmac.compare_digest(value.encode(), token.encode()):
            raise ApiError(401, "authorization", "this server needs the header 'Authorization: Bearer <token>'")

    guarded = [Depends(authorised)]
    _add_error_handlers(app)

    @app.get("/docs", include_in_schema=False)
    def docs() -> HTMLResponse:
        return get_swagger_ui_html(
            openapi_url="/openapi.json",
            title="ovsg API",
            swagger_js_url=f"{DOCS_ASSETS}/swagger-ui-bundle.js",
            swagger_css_url=f"{DOCS_ASSETS}/swagger-ui.css",
            swagger_favicon_url=f"{DOCS_ASSETS}/favicon-32x32.png",
        )

    @app.get(DOCS_ASSETS + "/{name}", include_in_schema=False)
    def docs_asset(name: str) -> FileResponse:
        if name not in SWAGGER_FILES:
            raise ApiError(404, "name", f"no documentation asset {name!r}")
        return FileResponse(Path(swagger_ui_bundle.swagger_ui_path) / name)

    @app.get("/health")
    def health() -> dict[str, Any]:
        return {"status": "ok", "version": __version__, "scenes": sorted(session.scenes)}

    @app.get("/scenes", dependencies=guarded)
    def scenes() -> dict[str, Any]:
        return {"scenes": [s.describe() for s in list(session.scenes.values())]}

    @app.post("/scenes", status_code=201, dependencies=guarded)
    async def upload(request: Request, name: str) -> dict[str, Any]:
        """Upload a scene file (the JSON of docs/scene_format.md as the body) under ``?name=``."""
        try:
            name = scene_name(name)
        except ValueError as err:
            raise ApiError(422, "name", str(err)) from None
        if name in session.scenes:
            raise ApiError(409, "name", f"a scene named {name!r} is already loaded; DELETE /scenes/{name} first")
        data = _scene_json(await _read_body(request, limits.upload_bytes))
        try:
            spec = parse_scene(data, source=f"uploaded scene {name!r}")
        except SceneFileError as err:
            raise ApiError(422, "body", str(err)) from None
        try:
            loaded = await run(lambda: session.add(name, spec, "upload"), None)
        except ValueError as err:  # another upload took the name meanwhile, or the scene cannot be encoded
            taken = name in session.scenes
            raise ApiError(409 if taken else 422, "name" if taken else "body", str(err)) from None
        return loaded.describe()

    @app.delete("/scenes/{name}", dependencies=guarded)
    async def delete(name: str) -> dict[str, Any]:
        try:
            await run(lambda: session.remove(name), None)
        except UnknownSceneError as err:
            raise ApiError(404, "name", str(err.args[0])) from None
        return {"deleted": name}

    @app.post("/ground", dependencies=guarded)
    async def ground(body: GroundRequest) -> dict[str, Any]:
        """Exactly what ``ovsg ground SCENE QUERY --json`` prints with the same options."""
        return await run(
            _refusing(lambda: session.ground(body.scene, body.query, body.options())), limits.query_seconds
        )

    @app.post("/parse", dependencies=guarded)
    async def parse(body: ParseRequest) -> dict[str, Any]:
        """Exactly what ``ovsg parse QUERY --json`` prints."""
        return await run(_refusing(lambda: session.parse(body.query, body.parser, body.scene)), limits.query_seconds)

    if page is not None:
        from ovsg.view.figure import answer_figure

        @app.get("/", response_class=HTMLResponse, include_in_schema=False)
        def index() -> str:
            return page(session, token is not None)

        @app.get("/plotly.min.js", include_in_schema=False)
        def plotly_js() -> Response:
            from ovsg.view.page import plotly_script

            return Response(plotly_script(), media_type="application/javascript")

        @app.post("/view", dependencies=guarded)
        async def view(body: ViewRequest) -> dict[str, Any]:
            """The viewer's figure (plotly JSON) for a query, and the ``/ground`` document it shows."""

            def draw() -> dict[str, Any]:
                answer = session.answer(body.scene, body.query, body.options())
                figure = answer_figure(session.scene(body.scene).spec, answer.document(), body.selected)
                return {"figure": json.loads(figure.to_json()), "answer": answer.document()}

            return await run(_refusing(draw), limits.query_seconds)

    return app


def _refusing(fn: Callable[[], T]) -> Callable[[], T]:
    """``fn`` with what a bad query raises turned into 4xx errors naming the field."""

    def call() -> T:
        try:
            return fn()
        except UnknownSceneError as err:
            raise ApiError(404, "scene", str(err.args[0])) from None
        except GroundingError as err:
            raise ApiError(422, "query", str(err)) from None
        except ValueError as err:
            raise ApiError(400, "query", str(err)) from None

    return call


async def _read_body(request: Request, limit: int) -> bytes:
    """The body, refused with 413 as soon as it is known to pass ``limit`` (by its header or as it streams)."""
    declared = request.headers.get("content-length")
    if declared is not None and declared.isdigit() and int(declared) > limit:
        raise ApiError(413, "body", f"the upload is {int(declared)} bytes; this server takes at most {limit}")
    chunks, size = [], 0
    try:
        async for chunk in request.stream():
            size += len(chunk)
            if size > limit:
                raise ApiError(413, "body", f"the upload passes this server's limit of {limit} bytes")
            chunks.append(chunk)
    except ClientDisconnect:
        raise ApiError(400, "body", "the client disconnected before sending the whole body") from None
    return b"".join(chunks)


def _scene_json(raw: bytes) -> Any:
    try:
        return decode_json(raw.decode("utf-8"), "the scene file")  # its nesting is checked first (no RecursionError)
    except UnicodeDecodeError:
        raise ApiError(400, "body", "the scene file is not UTF-8 text") from None
    except SceneFileError as err:
        raise ApiError(400, "body", str(err)) from None


def _add_error_handlers(app: FastAPI) -> None:
    @app.exception_handler(ApiError)
    async def api_error(request: Request, err: ApiError) -> JSONResponse:
        return JSONResponse(error_body(err.field, err.message), status_code=err.status)

    @app.exception_handler(RequestValidationError)
    async def invalid(request: Request, err: RequestValidationError) -> JSONResponse:
        first = err.errors()[0]
        loc = list(first.get("loc", ()))
        where = [str(part) for part in (loc[1:] if loc[:1] in (["body"], ["query"], ["path"]) else loc)]
        message = str(first.get("msg", "invalid")).removeprefix("Value error, ")
        return JSONResponse(error_body(".".join(where) or "body", message), status_code=422)

    @app.exception_handler(StarletteHTTPException)
    async def http_error(request: Request, err: StarletteHTTPException) -> JSONResponse:
        return JSONResponse(error_body(None, str(err.detail)), status_code=err.status_code, headers=err.headers)

    @app.exception_handler(Exception)
    async def bug(request: Request, err: Exception) -> JSONResponse:
        log.exception("internal error on %s %s", request.method, request.url.path)
        return JSONResponse(error_body(None, "internal error; the server's log has the details"), status_code=500)
