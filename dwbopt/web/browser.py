"""The page driven in a real headless Chromium (Debian's ``/usr/bin/chromium``, by Playwright):
what the end-to-end test, ``dwbopt bench``'s latency row and ``dwbopt serve --screenshots``
all run.

:func:`served` runs the app on a free port in a thread of this process; :class:`Session` opens
the page and does what a user does: open a file, type a hardpoint, run a solve, download a
table, each step waiting for the page to show its result.
"""

from __future__ import annotations

import contextlib
import secrets
import shutil
import tempfile
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np

#: Chromium's flags for a closed network, as root, with no GPU (software WebGL).
CHROMIUM_FLAGS = ("--no-sandbox", "--disable-gpu", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync", "--no-first-run",
                  "--disable-quic", "--enable-unsafe-swiftshader")


def chromium() -> str | None:
    """Debian's chromium, if installed, and Playwright to drive it: the path, or None."""
    try:
        import playwright  # noqa: F401
    except ImportError:
        return None
    return shutil.which("chromium")


@contextlib.contextmanager
def served(root: Path, plots: bool = False) -> Iterator[str]:
    """The app serving ``root`` on a free port of 127.0.0.1 until the block ends: its URL
    with the token.  Its solves' folders go to a temporary folder, removed afterwards (a
    driven session leaves nothing behind in the served folder)."""
    import uvicorn

    from .app import create_app, free_socket

    token = secrets.token_urlsafe(16)
    sock = free_socket()
    scratch = tempfile.TemporaryDirectory(prefix="dwbopt-web-")
    app = create_app(root, token, plots, Path(scratch.name))
    server = uvicorn.Server(uvicorn.Config(app, log_level="warning", lifespan="on"))
    thread = threading.Thread(target=server.run, kwargs={"sockets": [sock]}, daemon=True)
    thread.start()
    while not server.started:
        time.sleep(0.02)
    try:
        yield f"http://127.0.0.1:{sock.getsockname()[1]}/?token={token}"
    finally:
        server.should_exit = True
        thread.join(10)
        sock.close()
        scratch.cleanup()


class Session:
    """One browser tab on the page."""

    def __init__(self, url: str, width: int = 1500, height: int = 1000) -> None:
        from playwright.sync_api import sync_playwright

        self.url = url
        self._pw = sync_playwright().start()
        self.browser = self._pw.chromium.launch(executable_path=chromium(), args=list(CHROMIUM_FLAGS))
        self.page = self.browser.new_page(viewport={"width": width, "height": height},
                                          accept_downloads=True)
        self.errors: list[str] = []
        self.page.on("pageerror", lambda e: self.errors.append(str(e)))

    def close(self) -> None:
        self.browser.close()
        self._pw.stop()

    def __enter__(self) -> Session:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def js(self, expression: str):
        return self.page.evaluate(expression)

    def updates(self) -> int:
        return int(self.js("(window.dwbopt && window.dwbopt.updates) || 0"))

    def open(self, file: str, timeout_s: float = 60.0) -> None:
        """Open ``file`` (relative to the served folder) and wait for its curves."""
        self.page.goto(f"{self.url}&open={file}")
        self.page.wait_for_function("window.dwbopt && window.dwbopt.updates >= 1",
                                    timeout=timeout_s * 1000)

    def curve(self, quantity: str) -> list[float | None]:
        """The edited layout's first curve of ``quantity`` as the chart holds it."""
        return self.js(f"window.dwbopt.curves ? window.dwbopt.curves['{quantity}'] : null")

    def edit(self, point: str, axis: str, value: float, timeout_s: float = 30.0) -> float:
        """Type ``value`` into the table's cell of ``point``'s ``axis`` and wait until the page
        has redrawn: the milliseconds from the edit to the new curves and scene drawn."""
        before = self.updates()
        cell = self.page.locator(f'#points tr[data-point="{point}"] input[data-axis="{"xyz".index(axis)}"]')
        cell.fill(f"{value:g}")         # a change event, as typing and leaving the cell
        cell.dispatch_event("change")   # (a second one is no edit: the page ignores it)
        self.page.wait_for_function(f"window.dwbopt.updates > {before} && !window.dwbopt.busy",
                                    timeout=timeout_s * 1000)
        return float(self.js("window.dwbopt.latencies[window.dwbopt.latencies.length - 1]"))

    def click_and_wait(self, selector: str, timeout_s: float = 30.0) -> None:
        """Click ``selector`` (undo, redo …) and wait until the page has redrawn."""
        before = self.updates()
        self.page.click(selector)
        self.page.wait_for_function(f"window.dwbopt.updates > {before} && !window.dwbopt.busy",
                                    timeout=timeout_s * 1000)

    def solve(self, timeout_s: float = 300.0) -> str:
        """Press Solve and wait for the result: its headline."""
        self.page.click("#solve")
        self.page.wait_for_selector("#result:not([hidden])", timeout=timeout_s * 1000)
        return self.page.inner_text("#result-message")

    def binding(self) -> list[str]:
        return self.page.locator("#binding li").all_inner_texts()

    def download(self, kind: str, folder: Path) -> Path:
        with self.page.expect_download() as info:
            self.page.click(f'[data-export="{kind}"]')
        target = folder / info.value.suggested_filename
        info.value.save_as(target)
        return target

    def screenshot(self, path: Path) -> None:
        self.page.screenshot(path=str(path))


def latency(root: Path, file: str, point: str, axis: str = "z", edits: int = 20) -> dict:
    """``edits`` edits of one hardpoint in the page (alternating ±1 mm), each timed from the
    change to the page redrawn (curves of 61 strokes × 3 racks and both corners' scene):
    the browser's milliseconds, the server's for the whole answer and for the curves alone,
    median and 95th percentile."""
    with served(root) as url, Session(url) as s:
        s.open(file)
        start = float(s.js(f"window.dwbopt.state.file.hardpoints['{point}']['{'xyz'.index(axis)}']"))
        s.edit(point, axis, start + 0.5)         # the first request builds the functions
        n0 = len(s.js("window.dwbopt.serverMs"))
        browser = [s.edit(point, axis, start + (1.0 if k % 2 else -1.0)) for k in range(edits)]
        server = s.js("window.dwbopt.serverMs")[n0:]
        curves = s.js("window.dwbopt.curvesMs")[n0:]
    return {"edits": edits, "browser_median_ms": float(np.median(browser)),
            "browser_p95_ms": float(np.percentile(browser, 95)),
            "server_median_ms": float(np.median(server)), "server_p95_ms": float(np.percentile(server, 95)),
            "curves_median_ms": float(np.median(curves)), "curves_p95_ms": float(np.percentile(curves, 95))}


def screenshots(root: Path, layout: str, problem: str, folder: Path) -> list[Path]:
    """The page's pictures: a layout opened, a hardpoint edited, a problem solved."""
    folder.mkdir(parents=True, exist_ok=True)
    shots = []
    with served(root, plots=False) as url, Session(url) as s:
        s.open(layout)
        shots.append(folder / "web_layout.png")
        s.screenshot(shots[-1])
        s.edit("tie_rod_inner", "z", float(s.js(
            "window.dwbopt.state.file.hardpoints['tie_rod_inner'][2]")) + 8.0)
        shots.append(folder / "web_edited.png")
        s.screenshot(shots[-1])
        s.open(problem)
        s.solve()
        s.page.locator("#result").scroll_into_view_if_needed()
        shots.append(folder / "web_solved.png")
        s.page.screenshot(path=str(shots[-1]), full_page=True)
    return shots
