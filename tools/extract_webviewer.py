"""Extract rerun's version-matched web viewer from the installed rerun-sdk.

The ``rerun`` binary shipped in the rerun-sdk wheel (``rerun_cli/rerun``) serves its
own web viewer with ``--serve-web``.  This script starts that binary (not the
``.venv/bin/rerun`` Python wrapper, whose child would outlive a kill of the wrapper) on
127.0.0.1 with free ports, fetches the five files of the viewer, stops exactly the
process it started, and writes the files to ``OUT`` with ``index.html`` patched for a
static book:

* a relative ``?url=`` is resolved against the page (``new URL(u, location.href)``);
  the viewer rejects relative URLs otherwise;
* a Content-Security-Policy keeps every request on the page's origin
  (``connect-src 'self'``): no analytics, update check or examples manifest;
* the Google Fonts links are removed (the viewer falls back to its bundled font).

Usage: ``python tools/extract_webviewer.py OUT`` (``make book`` runs it into
``_build/.rerun-web/rerun``).  Exits 1 with one line on stderr when something fails.
"""

from __future__ import annotations

import argparse
import importlib.metadata
import importlib.util
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request
from pathlib import Path

FILES = ("index.html", "re_viewer.js", "re_viewer_bg.wasm", "favicon.ico", "apple-touch-icon.png")
STAMP = ".rerun-sdk-version"

#: Every request of the viewer page stays on its own origin.  The viewer needs inline
#: scripts and styles (its index.html), wasm compilation and blob/data URLs.
CSP = (
    "default-src 'self'; "
    "script-src 'self' 'unsafe-inline' 'wasm-unsafe-eval'; "
    "style-src 'self' 'unsafe-inline'; "
    "img-src 'self' data: blob:; "
    "font-src 'self' data:; "
    "worker-src 'self' blob:; "
    "connect-src 'self'"
)

_HOSTING = re.compile(r"Hosting a web-viewer at http://127\.0\.0\.1:(\d+)")


class ExtractError(RuntimeError):
    """The viewer could not be extracted; the message says why."""


def rerun_binary() -> Path:
    """The real ``rerun`` executable inside the installed rerun-sdk (``rerun_cli``)."""
    spec = importlib.util.find_spec("rerun_cli")
    if spec is None or spec.origin is None:
        raise ExtractError("rerun-sdk is not installed (pip install '.[viz]' or make venv)")
    exe = Path(spec.origin).with_name("rerun")
    if not os.access(exe, os.X_OK):
        raise ExtractError(f"no executable rerun binary at {exe}")
    return exe


def patch_index(html: str) -> str:
    """Patch the viewer's ``index.html`` for a static, offline book (see module docstring)."""
    old_url = 'url: query.getAll("url"),'
    if old_url not in html:
        raise ExtractError("index.html changed: cannot find where it reads ?url= (rerun upgrade?)")
    html = html.replace(
        old_url, 'url: query.getAll("url").map((u) => new URL(u, location.href).href),'
    )
    # no fonts from the web: drop the preconnect hints and the stylesheet
    html = re.sub(r'\s*<link\s+rel="preconnect"[^>]*/>', "", html)
    html = re.sub(r'\s*<link\s+href="https://fonts\.googleapis\.com[^>]*/>', "", html, flags=re.S)
    if "fonts.googleapis.com" in html:
        raise ExtractError("index.html changed: could not remove the Google Fonts links")
    head = "<head>"
    if head not in html:
        raise ExtractError("index.html changed: no <head> to put the CSP in")
    meta = f'<head>\n    <meta http-equiv="Content-Security-Policy" content="{CSP}" />'
    return html.replace(head, meta, 1)


def _wait_for_port(proc: subprocess.Popen, timeout: float) -> int:
    """Read the binary's log until it names the web viewer's port."""
    found: list[int] = []
    lines: list[str] = []

    def reader():
        for line in proc.stdout:  # type: ignore[union-attr]
            lines.append(line)
            m = _HOSTING.search(line)
            if m and not found:
                found.append(int(m.group(1)))

    threading.Thread(target=reader, daemon=True).start()
    t_end = time.monotonic() + timeout
    while time.monotonic() < t_end and not found:
        if proc.poll() is not None:
            break
        time.sleep(0.05)
    if not found:
        tail = "".join(lines[-5:]).strip().replace("\n", " | ")
        raise ExtractError(f"rerun --serve-web did not report its port within {timeout:.0f} s: {tail}")
    return found[0]


def _stop(proc: subprocess.Popen) -> None:
    """Stop the process this script started (terminate, then kill)."""
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout=5)


def fetch_viewer(dest: Path, *, timeout: float = 30.0) -> None:
    """Start the rerun binary, fetch the viewer's files into ``dest``, stop the binary."""
    exe = rerun_binary()
    with tempfile.TemporaryDirectory(prefix="rerun-cfg-") as cfg:
        # a private config dir with analytics disabled: nothing is sent, the user's
        # own rerun config is untouched
        env = dict(os.environ, XDG_CONFIG_HOME=cfg, HOME=cfg, RERUN_ANALYTICS_CI="1")
        subprocess.run([str(exe), "analytics", "disable"], env=env, check=False,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=timeout)  # fmt: skip
        proc = subprocess.Popen(
            [str(exe), "--serve-web", "--bind", "127.0.0.1", "--web-viewer-port", "0", "--port", "0"],
            env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
            stdin=subprocess.DEVNULL,
        )  # fmt: skip
        try:
            port = _wait_for_port(proc, timeout)
            for name in FILES:
                url = f"http://127.0.0.1:{port}/{name}"
                try:
                    with urllib.request.urlopen(url, timeout=timeout) as r:
                        data = r.read()
                except OSError as e:
                    raise ExtractError(f"could not fetch {url}: {e}") from None
                if not data:
                    raise ExtractError(f"{url} is empty")
                (dest / name).write_bytes(data)
        finally:
            _stop(proc)
    if not (dest / "re_viewer_bg.wasm").read_bytes()[:4] == b"\0asm":
        raise ExtractError("re_viewer_bg.wasm is not a WebAssembly module")


def extract(out: Path, *, force: bool = False) -> bool:
    """Extract and patch the viewer into ``out``; skip when it already matches the SDK.

    Returns ``True`` when files were written.
    """
    version = importlib.metadata.version("rerun-sdk")
    stamp = out / STAMP
    if not force and stamp.is_file() and stamp.read_text().strip() == version:
        if all((out / f).is_file() for f in FILES):
            return False
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=".rerun-web-", dir=out.parent))
    tmp.chmod(0o755)
    try:
        fetch_viewer(tmp)
        index = tmp / "index.html"
        index.write_text(patch_index(index.read_text(encoding="utf-8")), encoding="utf-8")
        (tmp / STAMP).write_text(version + "\n")
        if out.exists():
            shutil.rmtree(out)
        tmp.rename(out)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp)
    return True


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", type=Path, help="folder for the viewer's files")
    ap.add_argument("--force", action="store_true", help="extract even when up to date")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    try:
        wrote = extract(args.out, force=args.force)
    except (ExtractError, OSError, subprocess.SubprocessError) as e:
        print(f"extract_webviewer: {e}", file=sys.stderr)
        return 1
    if wrote:
        version = importlib.metadata.version("rerun-sdk")
        print(f"rerun {version} web viewer -> {args.out} in {time.perf_counter() - t0:.2f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
