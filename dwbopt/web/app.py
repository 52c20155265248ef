"""The web app: a Starlette application (:func:`create_app`) and the server that runs it on
127.0.0.1 (:func:`serve`).

Every request but the page's own files needs the run's token (the ``X-Token`` header, or
``?token=`` where a browser cannot set a header: an event stream, a download).  Every path a
request names, and every file a layout or problem refers to, must lie under the folder the
server was started in (:func:`dwbopt.io.yamlio.confined_to`); bodies are at most
:data:`MAX_BODY` bytes and each client at most :data:`RATE` requests a second.  The page keeps
its own edits (each tab its own), so the server holds nothing of a tab's but its jobs.

API (JSON):

* ``GET /api/files``: the folder's YAML files, as layouts and problems;
* ``POST /api/layout`` ``{path, text?, hardpoints?}``: the layout (edited) as a table and YAML;
* ``POST /api/curves`` ``{path, text?, hardpoints?, strokes, racks, quantities}``;
* ``POST /api/scene`` ``{path, text?, hardpoints?, stroke, rack, roll}``;
* ``POST /api/update``: both of these at once (what an edit asks for), with ``server_ms``;
* ``POST /api/problem`` ``{path, text?}``: a problem file checked, what it asks, and its form
  (the free coordinates' boxes, the targets' and constraints' items);
* ``POST /api/problem/form`` ``{path, text?, design, targets, constraints}``: a form applied to
  the problem's YAML (checked), as ``/api/problem`` answers;
* ``POST /api/save`` ``{path, text}``: a YAML file written (under the folder, checked first);
* ``POST /api/run/KIND`` ``{path, text?, starts?, seed?, points?}`` (KIND: solve, explore or
  pareto) → ``{job}``; ``GET /api/jobs/ID`` (its log and result),
  ``GET /api/jobs/ID/events`` (the same as a server-sent event stream), ``DELETE /api/jobs/ID``;
* ``POST /api/export`` ``{path, text?, hardpoints?, format: yaml|csv|xlsx, frame}``: a download;
* ``GET /api/report/JOB/FILE``: a file of a solve's result folder (its ``report.html`` …).
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import secrets
import socket
import tempfile
import threading
import time
import webbrowser
from collections import defaultdict, deque
from pathlib import Path

import numpy as np
from starlette.applications import Starlette
from starlette.concurrency import run_in_threadpool
from starlette.middleware import Middleware
from starlette.requests import Request
from starlette.responses import FileResponse, JSONResponse, Response, StreamingResponse
from starlette.routing import Mount, Route
from starlette.staticfiles import StaticFiles
from starlette.types import ASGIApp, Receive, Scope, Send

from ..errors import DwboptError, InputError
from ..io.yamlio import MAX_FILE_BYTES, confined_to
from .jobs import Jobs

STATIC = Path(__file__).resolve().parent / "static"
#: The largest request body (a layout or problem file is at most MAX_FILE_BYTES, plus JSON).
MAX_BODY = MAX_FILE_BYTES + 64 * 1024
#: Requests per second one client may make (an edit, a drag: a few dozen a second at most).
RATE = 60
#: YAML files listed from the folder (a results tree may hold thousands).
MAX_FILES = 500


def _too_large() -> JSONResponse:
    return JSONResponse({"error": f"request body over {MAX_BODY:,} bytes"}, 413)


def _is_problem(text: str) -> bool:
    """Whether a YAML file's text is a problem's (else a layout's, if anything of dwbopt's)."""
    return any(line.startswith(("design:", "targets:", "start:")) for line in text.splitlines())


def _is_layout(text: str) -> bool:
    return any(line.startswith(("corner:", "corners:")) for line in text.splitlines())


class Guard:
    """ASGI middleware: the token, the body size and the request rate, before any route."""

    def __init__(self, app: ASGIApp, token: str, rate: int = RATE) -> None:
        self.app, self.token, self.rate = app, token, rate
        self.seen: dict[str, deque] = defaultdict(deque)

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        request = Request(scope)
        path = scope["path"]
        if path.startswith("/api/"):
            given = request.headers.get("x-token") or request.query_params.get("token", "")
            if not secrets.compare_digest(given, self.token):
                await JSONResponse({"error": "missing or wrong token"}, 403)(scope, receive, send)
                return
            client = scope.get("client") or ("?", 0)
            window = self.seen[client[0]]
            now = time.monotonic()
            while window and now - window[0] > 1.0:
                window.popleft()
            if len(window) >= self.rate:
                await JSONResponse({"error": "too many requests"}, 429)(scope, receive, send)
                return
            window.append(now)
        length = request.headers.get("content-length")
        if length is not None and (not length.isdigit() or int(length) > MAX_BODY):
            await _too_large()(scope, receive, send)
            return
        total = 0

        async def limited() -> dict:
            nonlocal total
            message = await receive()
            total += len(message.get("body", b""))
            if total > MAX_BODY:
                raise _TooLarge
            return message

        try:
            await self.app(scope, limited, send)
        except _TooLarge:
            await _too_large()(scope, receive, send)


class _TooLarge(Exception):
    pass


def create_app(root: Path, token: str, plots: bool = True, results: Path | None = None) -> Starlette:
    """The application serving the folder ``root`` to clients holding ``token``; its solves'
    folders go to ``results`` (default ``root/results``)."""
    from ..analysis.functions import compile_analysis

    root = Path(root).resolve()
    jobs = Jobs(root, plots, results)
    compile_analysis()      # an edit's curves from compiled code, once it is built

    def inside(name: object, suffixes: tuple[str, ...] = (".yaml", ".yml")) -> Path:
        if not isinstance(name, str) or not name:
            raise InputError("request", "path", "needs a file name under the served folder")
        path = (root / name).resolve()
        if not path.is_relative_to(root):
            raise InputError(name, None, "lies outside the folder dwbopt serves")
        if path.suffix.lower() not in suffixes:
            raise InputError(name, None, f"is not a {' or '.join(suffixes)} file")
        return path

    async def body(request: Request) -> dict:
        try:
            data = json.loads(await request.body() or b"{}")
        except (json.JSONDecodeError, UnicodeDecodeError):
            raise InputError("request", None, "is not JSON") from None
        if not isinstance(data, dict):
            raise InputError("request", None, "must be a JSON object")
        text = data.get("text")
        if text is not None and not isinstance(text, str):
            raise InputError("request", "text", "must be the file's text")
        return data

    def confined(fn):
        """Run ``fn`` in a worker thread with every file read confined to the folder; a
        user's fault is a 400 with its one line, never a traceback."""
        async def endpoint(request: Request) -> Response:
            try:
                data = await body(request) if request.method in ("POST", "PUT") else {}

                def run():
                    with confined_to(root):
                        return fn(request, data)

                result = await run_in_threadpool(run)
            except DwboptError as exc:
                return JSONResponse({"error": str(exc)}, 400)
            return result if isinstance(result, Response) else JSONResponse(result)
        return endpoint

    def layout_of(data: dict):
        from .payloads import edited

        return edited(inside(data.get("path")), data.get("text"), data.get("hardpoints"))

    def files(request: Request, data: dict) -> dict:
        found = {"layouts": [], "problems": []}
        for path in sorted(root.rglob("*.yaml"))[:MAX_FILES]:
            rel = path.relative_to(root).as_posix()
            if rel.startswith((".", "results/web-")) or "/." in rel:
                continue
            with open(path, encoding="utf-8", errors="replace") as fh:
                head = fh.read(4000)
            kind = "problems" if _is_problem(head) else "layouts" if _is_layout(head) else None
            if kind:
                found[kind].append(rel)
        return found

    def layout(request: Request, data: dict) -> dict:
        from .payloads import layout_payload

        return layout_payload(layout_of(data))

    def curves(request: Request, data: dict) -> dict:
        from .payloads import curves as compute

        t0 = time.perf_counter()
        lay = layout_of(data)
        try:
            strokes = np.array([float(v) for v in data.get("strokes", np.linspace(-30, 30, 61))])
            racks = np.array([float(v) for v in data.get("racks", [0.0])])
        except (TypeError, ValueError):
            raise InputError("request", "strokes", "needs numbers") from None
        quantities = data.get("quantities") or []
        if not isinstance(quantities, list) or not all(isinstance(q, str) for q in quantities):
            raise InputError("request", "quantities", "needs a list of names")
        out = compute(lay, strokes, racks, quantities)
        out["server_ms"] = 1000 * (time.perf_counter() - t0)
        return out

    def update(request: Request, data: dict) -> dict:
        """An edit's whole answer in one request: the curves and the scene (one thread's
        work, not two contending for the interpreter)."""
        t0 = time.perf_counter()
        out = {"curves": curves(request, data), "scene": scene(request, data)}
        out["server_ms"] = 1000 * (time.perf_counter() - t0)
        return out

    def scene(request: Request, data: dict) -> dict:
        from .payloads import scene as compute

        try:
            state = [float(data.get(k, 0.0)) for k in ("stroke", "rack", "roll")]
        except (TypeError, ValueError):
            raise InputError("request", "stroke", "needs numbers") from None
        return compute(layout_of(data), *state)

    def problem(request: Request, data: dict) -> dict:
        from ..io.problem_file import problem_form, read_problem
        from ..io.yamlio import load_yaml, read_text_file

        path = inside(data.get("path"))
        text = data.get("text")
        if text is None:
            text = read_text_file(path)
        p = read_problem(path, text)
        plain = load_yaml(path, text).data
        start = plain.get("start")
        start_path = None
        if isinstance(start, str) and (path.parent / start).resolve().is_relative_to(root):
            start_path = (path.parent / start).resolve().relative_to(root).as_posix()
        return {"name": p.name, "text": text, "start": p.start.name, "start_path": start_path,
                "form": problem_form(p, plain),
                "free": [{"name": f.name, "lower": f.lower, "upper": f.upper} for f in p.free],
                "targets": [{"quantity": t.quantity, "at": t.selection.label} for t in p.targets],
                "constraints": [{"quantity": c.quantity, "at": c.selection.label,
                                 "min": c.lower, "max": c.upper} for c in p.constraints],
                "points": int(p.n_points)}

    def form(request: Request, data: dict) -> dict:
        """A problem form applied to the problem's YAML: the new text, checked, and its
        summary (as :func:`problem` gives it)."""
        from ..io.problem_file import with_form

        lists = {k: data.get(k) or [] for k in ("design", "targets", "constraints")}
        if not all(isinstance(v, list) for v in lists.values()):
            raise InputError("request", "design", "the form's design, targets and constraints are lists")
        text = with_form(inside(data.get("path")), data.get("text"), **lists)
        return problem(request, {"path": data.get("path"), "text": text})

    def save(request: Request, data: dict) -> dict:
        from ..io.layout_file import read_layout
        from ..io.problem_file import read_problem

        path = inside(data.get("path"))
        text = data.get("text")
        if not isinstance(text, str):
            raise InputError("request", "text", "needs the file's text")
        # Checked before it is written: a file the command line would refuse is not saved.
        (read_problem if _is_problem(text) else read_layout)(path, text)
        with tempfile.NamedTemporaryFile("w", encoding="utf-8", dir=path.parent, delete=False,
                                         suffix=".tmp") as fh:
            fh.write(text)
        Path(fh.name).replace(path)     # whole or not at all
        return {"saved": path.relative_to(root).as_posix()}

    def run(request: Request, data: dict) -> dict:
        from .jobs import KINDS, MAX_STARTS

        kind = request.path_params["kind"]
        if kind not in KINDS:
            raise InputError("request", "kind", f"'{kind}' is not one of {', '.join(KINDS)}")
        path = inside(data.get("path"))
        options = {}
        for key, top in (("starts", MAX_STARTS), ("seed", 2**32 - 1), ("points", 101)):
            if data.get(key) is not None:
                value = data[key]
                if not isinstance(value, int) or isinstance(value, bool) or not 0 <= value <= top:
                    raise InputError("request", key, f"a whole number from 0 to {top}")
                options[key] = value
        try:
            job = jobs.start(kind, path, data.get("text"), options)
        except RuntimeError as exc:
            raise InputError("request", None, str(exc)) from None
        return {"job": job.id}

    def job_state(job) -> dict:
        result = next((d for k, d in job.log if k == "done"), None)
        return {"job": job.id, "state": job.state,
                "log": [[k, d] for k, d in job.log if k != "done"], "result": result}

    def job(request: Request, data: dict) -> Response:
        j = jobs.get(request.path_params["job"])
        if j is None:
            return JSONResponse({"error": "no such job"}, 404)
        if request.method == "DELETE":
            jobs.cancel(j.id)
        return JSONResponse(job_state(j))

    async def events(request: Request) -> Response:
        j = jobs.get(request.path_params["job"])
        if j is None:
            return JSONResponse({"error": "no such job"}, 404)

        async def stream():
            sent = 0
            while True:
                await run_in_threadpool(j.drain)
                while sent < len(j.log):
                    kind, data = j.log[sent]
                    sent += 1
                    yield f"event: {kind}\ndata: {json.dumps(data)}\n\n"
                if j.state != "running":
                    yield f"event: end\ndata: {json.dumps(j.state)}\n\n"
                    return
                if await request.is_disconnected():
                    return
                await asyncio.sleep(0.1)

        return StreamingResponse(stream(), media_type="text/event-stream")

    def export(request: Request, data: dict) -> Response:
        from ..io.hardpoint_table import FRAMES, write_table
        from ..io.layout_file import layout_yaml

        lay = layout_of(data)
        fmt = data.get("format", "yaml")
        frame = data.get("frame", "dwbopt")
        if frame not in FRAMES:
            raise InputError("request", "frame", f"'{frame}' is not one of {', '.join(FRAMES)}")
        if fmt == "yaml":
            return Response(layout_yaml(lay), media_type="application/x-yaml", headers={
                "content-disposition": f'attachment; filename="{lay.name}.yaml"'})
        if fmt not in ("csv", "xlsx"):
            raise InputError("request", "format", "is one of yaml, csv, xlsx")
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / f"{lay.name}.{fmt}"
            write_table(lay, out, frame)
            content = out.read_bytes()
        media = "text/csv" if fmt == "csv" else (
            "application/vnd.openxmlformats-officedocument.spreadsheetml.sheet")
        return Response(content, media_type=media, headers={
            "content-disposition": f'attachment; filename="{lay.name}.{fmt}"'})

    def report(request: Request, data: dict) -> Response:
        j = jobs.get(request.path_params["job"])
        if j is None or j.state != "done":
            return JSONResponse({"error": "no finished solve of that id"}, 404)
        target = (j.folder / request.path_params["file"]).resolve()
        if not target.is_relative_to(j.folder.resolve()) or not target.is_file():
            return JSONResponse({"error": "no such file in the result"}, 404)
        return FileResponse(target)

    async def index(request: Request) -> Response:
        return FileResponse(STATIC / "index.html")

    async def no_icon(request: Request) -> Response:
        return Response(status_code=204)

    routes = [
        Route("/", index),
        Route("/favicon.ico", no_icon),
        Route("/api/files", confined(files)),
        Route("/api/layout", confined(layout), methods=["POST"]),
        Route("/api/curves", confined(curves), methods=["POST"]),
        Route("/api/scene", confined(scene), methods=["POST"]),
        Route("/api/update", confined(update), methods=["POST"]),
        Route("/api/problem", confined(problem), methods=["POST"]),
        Route("/api/problem/form", confined(form), methods=["POST"]),
        Route("/api/save", confined(save), methods=["POST"]),
        Route("/api/run/{kind}", confined(run), methods=["POST"]),
        Route("/api/jobs/{job}", confined(job), methods=["GET", "DELETE"]),
        Route("/api/jobs/{job}/events", events),
        Route("/api/export", confined(export), methods=["POST"]),
        Route("/api/report/{job}/{file:path}", confined(report)),
        Mount("/static", StaticFiles(directory=STATIC), name="static"),
    ]
    @contextlib.asynccontextmanager
    async def lifespan(app: Starlette):
        yield
        jobs.shutdown()     # no solve outlives the server

    app = Starlette(routes=routes, middleware=[Middleware(Guard, token=token)], lifespan=lifespan)
    app.state.jobs = jobs
    return app


def free_socket(port: int = 0) -> socket.socket:
    """A listening socket on 127.0.0.1 (``port`` 0: one the system picks)."""
    sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind(("127.0.0.1", port))
    except OSError as exc:
        sock.close()
        raise InputError("command line", "--port", f"{port} cannot be used ({exc.strerror})") from None
    sock.listen(64)
    return sock


def serve(root: Path, port: int = 0, open_browser: bool = True, opened: str = "") -> None:
    """Serve ``root`` until interrupted: print the URL (with the run's token), open it."""
    import uvicorn

    token = secrets.token_urlsafe(24)
    sock = free_socket(port)
    url = f"http://127.0.0.1:{sock.getsockname()[1]}/?token={token}" + (
        f"&open={opened}" if opened else "")
    config = uvicorn.Config(create_app(root, token), log_level="warning", lifespan="on")
    server = uvicorn.Server(config)
    print(f"dwbopt serve: {root} at {url}", flush=True)
    if open_browser:
        threading.Timer(0.5, webbrowser.open, (url,)).start()
    server.run(sockets=[sock])
