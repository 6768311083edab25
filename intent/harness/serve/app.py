"""The HTTP surface of ``intent serve``: one page, a small JSON API and a push channel,
on Starlette (served by uvicorn, :mod:`intent.harness.serve.server`).

============================  =================================================================
``GET /``                      the confirmation page (``static/``: HTML, CSS, JavaScript)
``GET /api/state``             the state (:meth:`Controller.state`)
``GET /api/events``            server-sent events: ``state`` (the state, on every change) and
                               ``frame`` (``{"frame": n}``, a new picture of the camera view)
``POST /api/point``            ``{"objects": [...]}`` the selection (names, or SPEC §8 objects
                               without ``--sim``; ``[]`` clears it), or ``{"x", "y"}`` a click on
                               the camera view (``--sim``)
``POST /api/answer``           ``{"yes": true|false, "id": n}`` (``id``: the proposal meant)
``POST /api/user``             ``{"name": "..."}`` choose or create a user
``POST /api/reset``            the simulated table as built (``--sim``)
``GET /api/frame.png``         the camera view, the selection outlined, the proposal's parts striped
``GET /api/speech.wav``        the proposal spoken (where espeak-ng is installed)
============================  =================================================================

Every refusal is a 4xx with one line of JSON, ``{"error": "..."}``: malformed JSON 400, a
missing token 401, a wrong token, a foreign host or origin 403, an unknown path 404, a wrong
method 405, a refused change 409 (nothing proposed, busy, a stale proposal id), a body that
is too long 413, a body that is not JSON 415, a field that is wrong 422. A bug is a 500 with
one line, the traceback goes to the server's log, and the server goes on serving.

**The network.** On 127.0.0.1 (the default) only this machine reaches the page, and
requests must name this machine as their host (a web page elsewhere that makes the browser
call ``127.0.0.1`` through a rebound name is refused), and a change must not come from a
page of another origin. On any other address every request needs the token printed at
start: ``Authorization: Bearer <token>``, ``?token=<token>``, or the cookie the page's
address (``/?token=<token>``) sets for the files and pictures the browser fetches itself.
"""
from __future__ import annotations

import asyncio
import json
import math
import secrets
import sys
import traceback
from importlib import resources
from typing import Callable

from starlette.applications import Starlette
from starlette.concurrency import run_in_threadpool
from starlette.exceptions import HTTPException
from starlette.requests import Request
from starlette.responses import FileResponse, JSONResponse, Response, StreamingResponse
from starlette.routing import Mount, Route
from starlette.staticfiles import StaticFiles

from intent.errors import IntentError
from intent.harness.serve.state import Controller, Refused
from intent.inputs import decode, parse_json
from intent.messages import one_line

MAX_BODY = 16 * 1024          # bytes: every request of the API is a few dozen
KEEP_ALIVE_S = 15.0           # a comment on an idle push channel, so proxies keep it open
LOCAL_NAMES = ("127.0.0.1", "localhost")
COOKIE = "intent-token"        # the token, for what the page's browser fetches by itself


def error(status: int, message: str) -> JSONResponse:
    """The one shape of every refusal: ``{"error": "<one line>"}``."""
    line = one_line(message) or "error"
    return JSONResponse({"error": line}, status_code=status,
                        headers={"Cache-Control": "no-store"})


def static_dir():
    return resources.files("intent.harness.serve") / "static"


class Guard:
    """ASGI middleware: the host, origin and token checks of the module docstring."""

    def __init__(self, app, token: str | None, hosts: tuple[str, ...] | None):
        self.app, self.token, self.hosts = app, token, hosts

    async def __call__(self, scope, receive, send):
        if scope["type"] != "http":
            return await self.app(scope, receive, send)
        headers = {k.decode("latin-1").lower(): v.decode("latin-1")
                   for k, v in scope.get("headers", [])}
        refusal = self._check(scope, headers)
        if refusal is not None:
            return await refusal(scope, receive, send)
        if self.token is None or scope["path"] != "/":
            return await self.app(scope, receive, send)

        async def send_with_cookie(message):
            # The page's own files and pictures are fetched by the browser, which cannot add
            # a header to them: the page's address gives it the token as a cookie.
            if message["type"] == "http.response.start":
                cookie = f"{COOKIE}={self.token}; Path=/; HttpOnly; SameSite=Strict"
                message = {**message, "headers": list(message.get("headers", []))
                           + [(b"set-cookie", cookie.encode("latin-1"))]}
            await send(message)

        return await self.app(scope, receive, send_with_cookie)

    def _check(self, scope, headers) -> Response | None:
        host = headers.get("host", "")
        if self.hosts is not None and _hostname(host) not in self.hosts:
            return error(403, f"host {host or '(none)'!r} refused: this server answers "
                              f"{' or '.join(self.hosts)} only")
        origin = headers.get("origin")
        if origin is not None and scope["method"] not in ("GET", "HEAD") \
                and origin.split("://", 1)[-1] != host:
            return error(403, f"origin {origin!r} refused: changes come from this server's "
                              f"own page only")
        if self.token is not None:
            given = None
            auth = headers.get("authorization", "")
            if auth.lower().startswith("bearer "):
                given = auth[7:].strip()
            else:
                from http.cookies import SimpleCookie
                from urllib.parse import parse_qs
                values = parse_qs(scope.get("query_string", b"").decode("latin-1")).get("token")
                given = values[0] if values else None
                if given is None and "cookie" in headers:
                    jar = SimpleCookie()
                    jar.load(headers["cookie"])
                    given = jar[COOKIE].value if COOKIE in jar else None
            if not given:
                return error(401, "a token is needed: the one printed when the server "
                                  "started (Authorization: Bearer TOKEN, or ?token=TOKEN)")
            if not secrets.compare_digest(given.encode(), self.token.encode()):
                return error(403, "wrong token")
        return None


def _hostname(host: str) -> str:
    """``127.0.0.1:8000`` → ``127.0.0.1``; ``[::1]:80`` → ``::1``."""
    if host.startswith("["):
        return host[1:].split("]", 1)[0]
    return host.rsplit(":", 1)[0] if host.count(":") == 1 else host


async def _json_body(request: Request) -> dict:
    """The request's JSON object, or a Refused naming what is wrong with it."""
    kind = request.headers.get("content-type", "").split(";")[0].strip().lower()
    if kind != "application/json":
        raise Refused(415, f"the body must be JSON (Content-Type: application/json), "
                           f"got {kind or 'no content type'}")
    length = request.headers.get("content-length")
    if length is not None and (not length.isdigit() or int(length) > MAX_BODY):
        raise Refused(413, f"the body is longer than {MAX_BODY} bytes")
    body = b""
    async for chunk in request.stream():
        body += chunk
        if len(body) > MAX_BODY:
            raise Refused(413, f"the body is longer than {MAX_BODY} bytes")
    malformed = lambda message: Refused(400, f"malformed JSON: {message}")  # noqa: E731
    data = parse_json(decode(body, "request body", what="JSON body", error=malformed),
                      "request body", error=malformed)
    if not isinstance(data, dict):
        raise Refused(422, f"the body must be a JSON object, got {type(data).__name__}")
    return data


def _fields(data: dict, allowed: tuple[str, ...]) -> None:
    unknown = sorted(set(data) - set(allowed))
    if unknown:
        raise Refused(422, f"unknown field {unknown[0]!r} (fields: {', '.join(allowed)})")


def _only(data: dict, key: str, missing: str):
    """The value of a body whose one field is ``key`` (422 ``missing`` without it)."""
    _fields(data, (key,))
    if key not in data:
        raise Refused(422, missing)
    return data[key]


def _number(data: dict, key: str) -> float:
    value = data.get(key)
    if isinstance(value, bool) or not isinstance(value, (int, float)) \
            or not math.isfinite(value):
        raise Refused(422, f"'{key}' must be a number, got {json.dumps(value)}")
    return float(value)


def build_app(controller: Controller, token: str | None = None,
              hosts: tuple[str, ...] | None = LOCAL_NAMES,
              log: Callable[[str], None] | None = None) -> Starlette:
    """The Starlette application over ``controller``.

    ``token``: required on every request when given. ``hosts``: the host names requests may
    name (None: any, for a server reached under names this one cannot know).
    """
    log = log or (lambda line: print(line, file=sys.stderr, flush=True))

    async def page(request: Request):
        return FileResponse(str(static_dir() / "index.html"),
                            headers={"Cache-Control": "no-store"})

    async def get_state(request: Request):
        return JSONResponse(controller.state(), headers={"Cache-Control": "no-store"})

    async def post_point(request: Request):
        data = await _json_body(request)
        if "objects" in data:
            _fields(data, ("objects",))
            state = await run_in_threadpool(controller.point_objects, data["objects"])
        elif "x" in data or "y" in data:
            _fields(data, ("x", "y"))
            x, y = _number(data, "x"), _number(data, "y")
            state = await run_in_threadpool(controller.point_at, x, y)
        else:
            raise Refused(422, "give 'objects' (a list) or a click position 'x', 'y'")
        return JSONResponse(state)

    async def post_answer(request: Request):
        data = await _json_body(request)
        _fields(data, ("yes", "id"))
        if not isinstance(data.get("yes"), bool):
            raise Refused(422, f"'yes' must be true or false, got {json.dumps(data.get('yes'))}")
        pid = data.get("id")
        if pid is not None and (isinstance(pid, bool) or not isinstance(pid, int)):
            raise Refused(422, f"'id' must be a proposal id (an integer), got {json.dumps(pid)}")
        return JSONResponse(await run_in_threadpool(controller.answer, data["yes"], pid))

    async def post_not(request: Request):
        name = _only(await _json_body(request), "object",
                     "give the 'object' that was not the one pointed at")
        return JSONResponse(await run_in_threadpool(controller.not_object, name))

    async def post_user(request: Request):
        name = _only(await _json_body(request), "name", "give the user's 'name'")
        return JSONResponse(await run_in_threadpool(controller.choose_user, name))

    async def post_reset(request: Request):
        data = await _json_body(request)
        _fields(data, ())
        return JSONResponse(await run_in_threadpool(controller.reset_table))

    async def frame(request: Request):
        if controller.table is None:
            raise Refused(404, "no camera view: the server runs without --sim")
        latest = await run_in_threadpool(controller.frames.png)
        if latest is None:
            raise Refused(404, "no picture yet")
        number, data = latest
        return Response(data, media_type="image/png",
                        headers={"Cache-Control": "no-store", "X-Frame": str(number)})

    async def speech(request: Request):
        data = await run_in_threadpool(controller.spoken)
        return Response(data, media_type="audio/wav", headers={"Cache-Control": "no-store"})

    async def events(request: Request):
        loop = asyncio.get_running_loop()
        pending: dict[str, dict] = {"state": controller.state()}
        wake = asyncio.Event()

        def listener(kind: str, payload: dict) -> None:
            # From the changing thread: hand over to the loop; only the latest of each
            # kind is sent, so a slow client gets the present, not a backlog.
            def put():
                pending[kind] = payload
                wake.set()
            try:
                loop.call_soon_threadsafe(put)
            except RuntimeError:          # the loop is closing
                pass

        controller.subscribe(listener)
        wake.set()

        async def stream():
            try:
                while True:
                    try:
                        await asyncio.wait_for(wake.wait(), KEEP_ALIVE_S)
                    except asyncio.TimeoutError:
                        yield ": keep-alive\n\n"
                        continue
                    wake.clear()
                    sent = dict(pending)
                    pending.clear()
                    if "bye" in sent:         # the server stops: end the stream cleanly
                        return
                    for kind in ("state", "frame"):
                        if kind in sent:
                            yield f"event: {kind}\ndata: {json.dumps(sent[kind])}\n\n"
            finally:
                controller.unsubscribe(listener)

        return StreamingResponse(stream(), media_type="text/event-stream",
                                 headers={"Cache-Control": "no-store",
                                          "X-Accel-Buffering": "no"})

    async def refused(request: Request, exc: Refused):
        return error(exc.status, str(exc))

    async def bad_input(request: Request, exc: Exception):
        return error(422, str(exc).splitlines()[0] if str(exc) else type(exc).__name__)

    async def http_error(request: Request, exc: HTTPException):
        messages = {404: f"no such path: {request.url.path}",
                    405: f"{request.method} is not allowed on {request.url.path}"}
        return error(exc.status_code, messages.get(exc.status_code, exc.detail))

    async def crash(request: Request, exc: Exception):
        log("".join(traceback.format_exception(exc)).rstrip())
        first = (str(exc).splitlines() or [""])[0]
        return error(500, f"internal error: {type(exc).__name__}: {first}")

    from perception.errors import PerceptionError
    from robot.errors import RobotError

    routes = [
        Route("/", page),
        Route("/api/state", get_state),
        Route("/api/events", events),
        Route("/api/point", post_point, methods=["POST"]),
        Route("/api/answer", post_answer, methods=["POST"]),
        Route("/api/not", post_not, methods=["POST"]),
        Route("/api/user", post_user, methods=["POST"]),
        Route("/api/reset", post_reset, methods=["POST"]),
        Route("/api/frame.png", frame),
        Route("/api/speech.wav", speech),
        Mount("/static", app=StaticFiles(directory=str(static_dir())), name="static"),
    ]
    app = Starlette(routes=routes, exception_handlers={
        Refused: refused, IntentError: bad_input, PerceptionError: bad_input,
        RobotError: bad_input, HTTPException: http_error, Exception: crash})
    app.add_middleware(Guard, token=token, hosts=hosts)
    return app


__all__ = ["build_app", "error", "MAX_BODY", "LOCAL_NAMES"]
