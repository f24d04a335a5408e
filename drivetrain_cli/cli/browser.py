"""Open a page in headless Chromium and report what a reader would see broken.

Chromium is driven through the DevTools protocol over ``--remote-debugging-pipe`` (JSON messages
ended by a NUL byte on file descriptors 3 and 4), with the standard library only. The check loads
the page, collects console errors, uncaught exceptions and failed loads, reads every ``<img>``'s
``naturalWidth`` and takes a full-page screenshot.
"""

from __future__ import annotations

import base64
import contextlib
import json
import os
import select
import shutil
import subprocess
import tempfile
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from ..errors import DrivetrainError

#: executables tried, in order, when no browser is named
BROWSERS = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")

_IMAGES = (
    "JSON.stringify({images: Array.from(document.images).map(i => ({alt: i.alt, complete: "
    "i.complete, width: i.naturalWidth, height: i.naturalHeight})), height: "
    "document.documentElement.scrollHeight, width: document.documentElement.scrollWidth})"
)


class BrowserError(DrivetrainError):
    """The browser could not be started or did not answer in time."""


@dataclass(frozen=True)
class PageCheck:
    """What the browser saw. images : (alt text, naturalWidth [px]) of every ``<img>``.
    errors : console errors, exceptions and failed loads. screenshot : PNG of the whole page."""

    images: tuple[tuple[str, int], ...]
    errors: tuple[str, ...]
    screenshot: bytes
    size: tuple[int, int]
    sandbox: str = "sandboxed"  # or why it ran without Chromium's sandbox

    @property
    def broken(self) -> tuple[str, ...]:
        return tuple(alt for alt, width in self.images if width <= 0)

    @property
    def ok(self) -> bool:
        return not self.broken and not self.errors


def find_browser() -> str | None:
    """The path of a Chromium-family browser on PATH, or None."""
    for name in BROWSERS:
        found = shutil.which(name)
        if found:
            return found
    return None


class _Pipe:
    """One DevTools session over the browser's pipe: send commands, collect events."""

    def __init__(self, process: subprocess.Popen, write_fd: int, read_fd: int) -> None:
        self.process, self.write_fd, self.read_fd = process, write_fd, read_fd
        self.buffer = b""
        self.next_id = 0
        self.events: list[dict[str, Any]] = []

    def _message(self, deadline: float) -> dict[str, Any]:
        while b"\0" not in self.buffer:
            left = deadline - time.monotonic()
            if left <= 0 or not select.select([self.read_fd], [], [], left)[0]:
                raise BrowserError("the browser did not answer in time")
            chunk = os.read(self.read_fd, 1 << 16)
            if not chunk:
                raise BrowserError("the browser closed its DevTools pipe")
            self.buffer += chunk
        raw, self.buffer = self.buffer.split(b"\0", 1)
        return json.loads(raw)

    def call(self, method: str, session: str | None = None, timeout: float = 30.0, **params):
        self.next_id += 1
        ident = self.next_id
        message: dict[str, Any] = {"id": ident, "method": method, "params": params}
        if session:
            message["sessionId"] = session
        os.write(self.write_fd, json.dumps(message).encode() + b"\0")
        deadline = time.monotonic() + timeout
        while True:
            reply = self._message(deadline)
            if reply.get("id") == ident:
                if "error" in reply:
                    raise BrowserError(f"{method}: {reply['error'].get('message')}")
                return reply.get("result", {})
            self.events.append(reply)

    def wait_for(self, method: str, timeout: float = 30.0) -> None:
        deadline = time.monotonic() + timeout
        while not any(e.get("method") == method for e in self.events):
            self.events.append(self._message(deadline))


def _errors(events: list[dict[str, Any]]) -> list[str]:
    found = []
    for e in events:
        method, params = e.get("method"), e.get("params", {})
        if method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert"):
            texts = [str(a.get("value", a.get("description", ""))) for a in params.get("args", [])]
            found.append("console error: " + " ".join(texts))
        elif method == "Runtime.exceptionThrown":
            details = params.get("exceptionDetails", {})
            found.append("exception: " + str(details.get("text", details)))
        elif method == "Log.entryAdded" and params.get("entry", {}).get("level") == "error":
            entry = params["entry"]
            found.append(f"{entry.get('source', 'log')} error: {entry.get('text', '')}")
        elif method == "Network.loadingFailed":
            found.append(f"failed load: {params.get('errorText', '')}")
    return found


def check_page(page: Path, browser: str | None = None, width: int = 1200) -> PageCheck:
    """Load ``page`` in headless ``browser`` (default :func:`find_browser`) and check it.

    Chromium runs in its sandbox, except as root, where the sandbox cannot start (containers,
    CI), or when a sandboxed start fails (no user namespaces); :attr:`PageCheck.sandbox` says
    which."""
    executable = browser or find_browser()
    if executable is None:
        raise BrowserError(f"no Chromium found on PATH (tried {', '.join(BROWSERS)})")
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        return _check(executable, page, width, "without the sandbox: running as root")
    try:
        return _check(executable, page, width, None)
    except BrowserError as exc:
        return _check(
            executable, page, width, f"without the sandbox: a sandboxed start failed ({exc})"
        )


def _check(executable: str, page: Path, width: int, unsandboxed: str | None) -> PageCheck:
    """:func:`check_page` with the sandbox on (``unsandboxed`` None) or off, for that reason."""
    to_browser_r, to_browser_w = os.pipe()
    from_browser_r, from_browser_w = os.pipe()
    with tempfile.TemporaryDirectory(prefix="drivetrain-chromium-") as profile:
        args = [
            executable,
            "--headless",
            "--remote-debugging-pipe",
            *(["--no-sandbox"] if unsandboxed else []),
            "--disable-gpu",
            "--no-first-run",
            "--no-default-browser-check",
            "--disable-extensions",
            f"--user-data-dir={profile}",
            "about:blank",
        ]

        def child_fds() -> None:  # the browser reads fd 3 and writes fd 4
            import fcntl

            # copies above 10 first, so that neither end is overwritten by the other's dup2
            ends = [fcntl.fcntl(fd, fcntl.F_DUPFD, 10) for fd in (to_browser_r, from_browser_w)]
            for fd, target in zip(ends, (3, 4), strict=True):
                os.dup2(fd, target)  # dup2's copy is inheritable
            for name in os.listdir("/dev/fd"):  # nothing else open passes into the browser
                if int(name) > 4:
                    with contextlib.suppress(OSError):
                        os.set_inheritable(int(name), False)

        # not pass_fds=(3, 4): Popen makes those inheritable in the child before preexec_fn
        # runs, which fails (EBADF) where the parent has no fd 3 or 4 open
        process = subprocess.Popen(
            args,
            close_fds=False,
            preexec_fn=child_fds,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        os.close(to_browser_r)
        os.close(from_browser_w)
        pipe = _Pipe(process, to_browser_w, from_browser_r)
        try:
            seen = _inspect(pipe, page.resolve().as_uri(), width)
            return replace(seen, sandbox=unsandboxed or "sandboxed")
        finally:
            with contextlib.suppress(BrowserError, OSError):
                pipe.call("Browser.close", timeout=5.0)
            try:
                process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
            os.close(to_browser_w)
            os.close(from_browser_r)


def _inspect(pipe: _Pipe, url: str, width: int) -> PageCheck:
    target = pipe.call("Target.createTarget", url="about:blank")["targetId"]
    session = pipe.call("Target.attachToTarget", targetId=target, flatten=True)["sessionId"]
    for domain in ("Page", "Runtime", "Log", "Network"):
        pipe.call(f"{domain}.enable", session)
    pipe.call(
        "Emulation.setDeviceMetricsOverride",
        session,
        width=width,
        height=900,
        deviceScaleFactor=1,
        mobile=False,
    )
    pipe.events.clear()
    pipe.call("Page.navigate", session, url=url)
    pipe.wait_for("Page.loadEventFired")
    found = json.loads(
        pipe.call("Runtime.evaluate", session, expression=_IMAGES)["result"]["value"]
    )
    clip = {"x": 0, "y": 0, "width": found["width"], "height": found["height"], "scale": 1}
    shot = pipe.call(
        "Page.captureScreenshot",
        session,
        format="png",
        clip=clip,
        captureBeyondViewport=True,
        timeout=60.0,
    )
    images = tuple((i["alt"], int(i["width"])) for i in found["images"])
    return PageCheck(
        images,
        tuple(_errors(pipe.events)),
        base64.b64decode(shot["data"]),
        (int(found["width"]), int(found["height"])),
    )
