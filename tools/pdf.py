"""The whole book as one PDF, built offline (``make pdf``).

Jupyter Book 1 writes every page into one HTML file (``--builder singlehtml``, the notebooks
from the execution cache); headless Chromium, the same one the browser tests drive, loads it
from a server on 127.0.0.1, waits for MathJax, and prints it with the book's print styles
(``book/_static/parachute.css``: no sidebars, tables and code wrapped to the page).  No LaTeX
and nothing from the network: the theme, MathJax and the fonts are all in the build.

Usage: ``python tools/pdf.py [--html _build/singlehtml] [--out _build/pdf/parachute.pdf]``.
Exit 2 when the single-page build or Chromium is missing; 1 when a request failed or left the
machine while the page loaded, or the PDF has fewer than ``--min-pages`` pages.
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import browser  # noqa: E402

FOOTER = ('<div style="font-size:8px;width:100%;text-align:center;color:#666">'
          '<span class="title"></span> · <span class="pageNumber"></span> / <span class="totalPages"></span></div>')


def page_count(pdf: bytes) -> int:
    """Pages of a PDF that Chromium (Skia) wrote: its page objects are not compressed."""
    return len(re.findall(rb"/Type\s*/Page(?![s\w])", pdf))


def _page(html: Path) -> str | None:
    """The single page's path under ``html``: Jupyter Book writes it as the root's name
    (``book/intro.html``) and an ``index.html`` that only redirects there."""
    index = html / "index.html"
    if not index.is_file():
        return None
    m = re.search(r'http-equiv="Refresh" content="0; url=([^"]+)"', index.read_text(encoding="utf-8"))
    target = m.group(1) if m else "index.html"
    if not (html / target).is_file():
        return None
    if "/" in target:
        # Sphinx writes the page's links relative to the build's root (``_static/...``), not to the
        # folder the page lands in: read a copy of it at the root, where those links resolve
        (html / "_single.html").write_bytes((html / target).read_bytes())
        return "_single.html"
    return target


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--html", default="_build/singlehtml", help="the single-page build (default %(default)s)")
    ap.add_argument("--out", default="_build/pdf/parachute.pdf", help="the PDF to write (default %(default)s)")
    ap.add_argument("--min-pages", type=int, default=1, help="fail (exit 1) below this many pages (default %(default)s)")
    args = ap.parse_args(argv)
    html, out = Path(args.html), Path(args.out)
    page = _page(html)
    if page is None:
        print(f"pdf: no {html / 'index.html'}: run `jupyter-book build . --builder singlehtml` (make pdf does)",
              file=sys.stderr)
        return 2
    if browser.chromium() is None:
        print("pdf: no Chromium (apt-get install -y chromium, or set CHROMIUM=/path)", file=sys.stderr)
        return 2
    out.parent.mkdir(parents=True, exist_ok=True)
    failed, away = [], []
    with browser.serve(html) as base, browser.launch() as ctx:
        pg = ctx.new_page()
        # the single page has no search index (the theme asks for one anyway): not part of the print
        pg.on("requestfailed", lambda r: None if r.url.endswith("/searchindex.js")
              else failed.append(f"{r.url} {r.failure}"))  # fmt: skip
        pg.on("request", lambda r: away.append(r.url) if not browser.is_local(r.url) else None)
        pg.goto(f"{base}/{page}", wait_until="load", timeout=300_000)
        pg.evaluate("() => (window.MathJax && MathJax.startup && MathJax.startup.promise) "
                    "? MathJax.startup.promise.then(() => true) : true")  # fmt: skip
        pg.emulate_media(media="print")
        pdf = pg.pdf(format="A4", print_background=True, display_header_footer=True, header_template="<div></div>",
                     footer_template=FOOTER, margin={"top": "16mm", "bottom": "16mm", "left": "14mm", "right": "14mm"})
        pg.close()
    if failed or away:
        print(f"pdf: {len(failed)} failed and {len(away)} off-machine requests: {(failed + away)[:5]}", file=sys.stderr)
        return 1
    pages = page_count(pdf)
    if pages < args.min_pages:
        print(f"pdf: only {pages} pages, fewer than --min-pages {args.min_pages}: the book did not print whole",
              file=sys.stderr)
        return 1
    out.write_bytes(pdf)
    print(f"pdf: wrote {out} ({pages} pages, {len(pdf) / 1e6:.1f} MB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
