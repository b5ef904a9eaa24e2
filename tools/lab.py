"""JupyterLab on 127.0.0.1 with the live rerun viewer working offline (``make lab``).

rerun-notebook's widget (``widget.js`` and its wasm) is served by the Jupyter server
itself (``extra_static_paths``) and ``RERUN_NOTEBOOK_ASSET`` points the widget there, so
the inline viewer loads from the same origin and nothing comes from app.rerun.io.
JupyterLab's news feed, update check and PyPI extension manager are turned off, and a
Content-Security-Policy header (``connect-src`` this server only) keeps the pages'
requests on 127.0.0.1.

Usage: ``python tools/lab.py [--port 8888] [--token TOKEN] [--no-open]``; prints the
URL with its token and runs until Ctrl-C.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import os
import secrets
import signal
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def widget_dir() -> Path:
    """rerun-notebook's static folder (``widget.js``, ``re_viewer_bg.wasm``)."""
    spec = importlib.util.find_spec("rerun_notebook")
    if spec is None or spec.origin is None:
        raise SystemExit("make lab: rerun-notebook is not installed (make venv installs the lock)")
    static = Path(spec.origin).parent / "static"
    if not (static / "widget.js").is_file():
        raise SystemExit(f"make lab: no widget.js in {static}")
    return static


def lab_env(port: int) -> dict[str, str]:
    """Environment of the server and its kernels: live viewer, assets from this server."""
    env = dict(os.environ)
    env.pop("PARACHUTE_STATIC", None)  # live session: notebooks show the inline viewer
    env["RERUN_NOTEBOOK_ASSET"] = f"http://127.0.0.1:{port}/static/widget.js"
    return env


def csp(port: int) -> str:
    """Content-Security-Policy of every page: connections only to this server.

    rerun-notebook's viewer asks api.github.com for rerun's latest release; this keeps
    it (and anything else in the page) on 127.0.0.1.
    """
    return (f"frame-ancestors 'self'; connect-src 'self' http://127.0.0.1:{port} "
            f"ws://127.0.0.1:{port} data: blob:")  # fmt: skip


def lab_command(port: int, token: str, root: Path = ROOT) -> list[str]:
    """The ``jupyter lab`` command line, bound to 127.0.0.1 and kept offline."""
    headers = json.dumps({"headers": {"Content-Security-Policy": csp(port)}})
    return [
        sys.executable, "-m", "jupyterlab",
        "--no-browser", "--ServerApp.ip=127.0.0.1", f"--ServerApp.port={port}",
        "--ServerApp.port_retries=0", f"--IdentityProvider.token={token}",
        f"--ServerApp.root_dir={root}", f"--ServerApp.extra_static_paths={widget_dir()}",
        "--LabApp.news_url=None",
        "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
        "--LabApp.extension_manager=readonly", f"--ServerApp.tornado_settings={headers}",
    ] + (["--allow-root"] if hasattr(os, "geteuid") and os.geteuid() == 0 else [])  # CI runs as root


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="JupyterLab on 127.0.0.1 with the live rerun viewer")
    ap.add_argument("--port", type=int, default=8888)
    ap.add_argument("--token", default=None, help="access token (default: a random one)")
    args = ap.parse_args(argv)
    token = args.token or secrets.token_hex(16)
    url = f"http://127.0.0.1:{args.port}/lab/tree/notebooks?token={token}"
    print(f"JupyterLab: {url}\n(open it in a browser; Ctrl-C stops the server)", flush=True)
    proc = subprocess.Popen(lab_command(args.port, token), env=lab_env(args.port), cwd=ROOT)

    def stop(signum, frame):
        raise KeyboardInterrupt

    # Ctrl-C or a plain kill of this script stops the server it started
    signal.signal(signal.SIGINT, stop)
    signal.signal(signal.SIGTERM, stop)
    try:
        return proc.wait()
    except KeyboardInterrupt:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
        return 0


if __name__ == "__main__":
    sys.exit(main())
