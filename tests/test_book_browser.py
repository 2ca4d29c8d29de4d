"""The rendered book in a real browser: every page loads without console errors, its figures
and equations render, and its internal links resolve; and it reads as a paper at 1280 px: no word
broken inside itself in a table or caption, no text overflowing its box outside a scroll box, no
code shown unless it teaches the API (tagged ``teaching``), no words of the project's history,
every figure and table with its own caption, every displayed equation within the column.
Screenshots of every page go to ``_build/screenshots``.

Needs Debian's ``chromium`` (``/usr/bin/chromium``) and Playwright's Python client (no browser
download). Builds the book first if ``_build/html`` is missing.
"""

import functools
import http.server
import os
import subprocess
import sys
import threading
from pathlib import Path
from urllib.parse import urljoin, urlparse

import pytest

ROOT = Path(__file__).resolve().parents[1]
HTML = Path(os.environ.get("SEADESIGN_BOOK_HTML", ROOT / "_build" / "html"))
CHROMIUM = os.environ.get("SEADESIGN_CHROMIUM", "/usr/bin/chromium")

pytestmark = pytest.mark.browser


@pytest.fixture(scope="module")
def site():
    if not (HTML / "index.html").is_file() or os.environ.get("SEADESIGN_REBUILD_BOOK"):
        jb = Path(sys.executable).with_name("jupyter-book")
        subprocess.run([str(jb), "build", str(ROOT), "-W", "-n", "--keep-going"], check=True, cwd=ROOT)
    handler = functools.partial(http.server.SimpleHTTPRequestHandler, directory=str(HTML))

    class Quiet(handler.func):
        def log_message(self, *args):
            """Keep the request log out of the test output."""

    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(Quiet, directory=str(HTML)))
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_address[1]}/"
    server.shutdown()
    server.server_close()
    thread.join(timeout=5)


@pytest.fixture(scope="module")
def browser():
    if not Path(CHROMIUM).exists():
        message = (f"Chromium not found at {CHROMIUM}: install Debian's chromium package "
                   "(sudo apt-get install chromium) to run the page checks")
        if os.environ.get("SEADESIGN_REQUIRE_BROWSER"):
            pytest.fail(message + " (SEADESIGN_REQUIRE_BROWSER is set: the browser test is required)")
        pytest.skip(message)
    from playwright.sync_api import Error as PlaywrightError
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        try:
            b = p.chromium.launch(executable_path=CHROMIUM, headless=True,
                                  args=["--no-sandbox", "--disable-gpu", "--disable-background-networking",
                                        "--disable-component-update", "--disable-sync", "--no-first-run",
                                        "--disable-quic"])
        except PlaywrightError as exc:  # present but not runnable (e.g. a stub or a broken install)
            message = (f"Chromium at {CHROMIUM} does not start ({str(exc).splitlines()[0]}): install Debian's "
                       "chromium package (sudo apt-get install chromium) to run the page checks")
            if os.environ.get("SEADESIGN_REQUIRE_BROWSER"):
                pytest.fail(message + " (SEADESIGN_REQUIRE_BROWSER is set: the browser test is required)")
            pytest.skip(message)
        yield b
        b.close()


def book_pages():
    pages = sorted(p.relative_to(HTML).as_posix() for p in HTML.rglob("*.html")
                   if not p.relative_to(HTML).as_posix().startswith(("_static", "_sources")))
    return [p for p in pages if p not in ("genindex.html", "search.html")]


API_PAGES = [f"book/api/{p.stem}.html" for p in sorted((ROOT / "book" / "api").glob("*.md"))]
SHOTS = ROOT / "_build" / "screenshots"

EXPECTED_PAGES = ["book/intro.html", "book/api.html", "book/references.html", "book/rerun.html", "book/bench.html"] + API_PAGES + [
    f"notebooks/{p.stem}.html" for p in sorted((ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb"))]


def test_every_page_renders(browser, site):
    pages = book_pages()
    missing = sorted(set(EXPECTED_PAGES) - set(pages))
    assert not missing, f"pages missing from the build: {missing}"
    problems = []
    for rel in EXPECTED_PAGES:
        problems += _check_page(browser, site, rel)
    assert not problems, "\n".join(problems)


#: The page width the layout checks use (a laptop browser window).
VIEWPORT = {"width": 1280, "height": 900}

#: Output cells wider than their box (a horizontal scrollbar), as "selector: scrollWidth > clientWidth".
OVERFLOW_JS = """() => Array.from(document.querySelectorAll('.cell_output, .output'))
    .filter(e => e.scrollWidth > e.clientWidth + 1)
    .map(e => `${e.className}: ${e.scrollWidth} > ${e.clientWidth}`)"""

#: Text printed as a table in an output (three or more lines of columns separated by runs of spaces).
TEXT_TABLE_JS = """() => Array.from(document.querySelectorAll('.cell_output pre, .output pre'))
    .filter(p => p.innerText.split('\\n').filter(l => /\\S {2,}\\S+ {2,}\\S/.test(l)).length >= 3)
    .map(p => p.innerText.slice(0, 80))"""


def _check_page(browser, site, rel):
    url = urljoin(site, rel)
    page = browser.new_page(viewport=VIEWPORT)
    errors, failed, external = [], [], []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on("requestfailed", lambda r: failed.append(r.url))
    page.on("response", lambda r: failed.append(f"{r.status} {r.url}") if r.status >= 400 else None)

    def route(r):
        host = urlparse(r.request.url).hostname
        if host not in ("127.0.0.1", None):
            external.append(r.request.url)
            return r.abort()
        return r.continue_()

    page.route("**/*", route)
    page.goto(url, wait_until="load")
    problems = []
    if page.locator(".math, .MathJax, mjx-container").count():
        page.wait_for_function("() => window.MathJax && window.MathJax.startup && window.MathJax.startup.promise",
                               timeout=20000)
        page.evaluate("() => window.MathJax.startup.promise")
        unrendered = page.evaluate(
            "() => Array.from(document.querySelectorAll('div.math, span.math'))"
            ".filter(e => !e.querySelector('mjx-container')).length")
        if unrendered:
            problems.append(f"{rel}: {unrendered} equation(s) not rendered by MathJax")
        if page.evaluate("() => document.querySelectorAll('mjx-merror').length"):
            problems.append(f"{rel}: MathJax reported a TeX error")
    broken_imgs = page.evaluate(
        "() => Array.from(document.images).filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.src)")
    problems += [f"{rel}: image does not load: {s}" for s in broken_imgs]
    if rel.startswith("notebooks/") and rel != "notebooks/08_scorecard.html":
        n_fig = page.locator("figure img").count()
        if n_fig == 0:
            problems.append(f"{rel}: no figure with an image")
        captions = page.evaluate("() => Array.from(document.querySelectorAll('figcaption')).map(c => c.innerText)")
        if not captions or not all(c.strip().startswith("Fig") for c in captions):
            problems.append(f"{rel}: figures lack numbered captions: {captions}")
    problems += [f"{rel}: output cell scrolls horizontally at {VIEWPORT['width']} px: {o}"
                 for o in page.evaluate(OVERFLOW_JS)]
    problems += [f"{rel}: a table printed as text instead of an HTML table: {t!r}"
                 for t in page.evaluate(TEXT_TABLE_JS)]
    if page.locator(".output.error, .output.traceback, .ansi-red-fg").count():
        problems.append(f"{rel}: a cell output shows an error")
    links = page.evaluate("() => Array.from(document.querySelectorAll('a[href]')).map(a => a.href)")
    for href in links:
        u = urlparse(href)
        if u.hostname != "127.0.0.1":
            continue
        target = HTML / u.path.lstrip("/")
        if u.path.endswith("/"):
            target = target / "index.html"
        if not target.exists():
            problems.append(f"{rel}: broken internal link {href}")
        elif u.fragment and target.suffix == ".html":
            text = target.read_text(errors="ignore")
            if f'id="{u.fragment}"' not in text and f"id='{u.fragment}'" not in text:
                problems.append(f"{rel}: link to a missing anchor {href}")
    problems += _reading_checks(page, rel)
    SHOTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(SHOTS / (rel.replace("/", "__").replace(".html", ".png"))), full_page=True)
    problems += [f"{rel}: console error: {e}" for e in errors]
    problems += [f"{rel}: failed request: {f}" for f in failed if "127.0.0.1" in f]
    problems += [f"{rel}: tried to load an external resource (offline machine): {e}" for e in external]
    page.close()
    return problems


#: Words of the project's history that a reader must not meet.
HISTORY_JS = r"""() => {
    const text = document.querySelector('main, article, body').innerText;
    return Array.from(text.matchAll(/.{0,40}\b(issues?|refactor\w*|old core)\b.{0,40}/gi)).map(m => m[0]);
}"""

#: Words broken across lines inside a table cell or a caption: a word whose Range has rectangles on
#: more than one line.
BROKEN_WORDS_JS = r"""() => {
    const out = [];
    const boxes = document.querySelectorAll('article td, article th, article caption, article figcaption');
    for (const box of boxes) {
        const walker = document.createTreeWalker(box, NodeFilter.SHOW_TEXT);
        let node;
        while ((node = walker.nextNode())) {
            const re = /[^\s\-\u2010-\u2014\/]+/g;  // a word; a hyphen, dash or slash is a break point
            let m;
            while ((m = re.exec(node.data))) {
                const r = document.createRange();
                r.setStart(node, m.index);
                r.setEnd(node, m.index + m[0].length);
                const tops = new Set(Array.from(r.getClientRects()).filter(q => q.width > 0)
                                     .map(q => Math.round(q.top)));
                if (tops.size > 1) out.push(m[0]);
            }
        }
    }
    return out.slice(0, 20);
}"""

#: Text wider than its box, or anything past the window's right edge, outside a scroll box.
OVERFLOW_TEXT_JS = r"""() => {
    const scrolls = el => {
        for (let a = el.parentElement; a; a = a.parentElement) {
            const o = getComputedStyle(a).overflowX;
            if (o === 'auto' || o === 'scroll') return true;
        }
        return false;
    };
    const W = document.documentElement.clientWidth;
    const out = [];
    for (const el of document.querySelectorAll('article p, article li, article td, article th, article caption, '
                                               + 'article figcaption, article h1, article h2, article h3, article dt, '
                                               + 'article dd, article img, article pre, article table')) {
        if (!el.getClientRects().length || scrolls(el)) continue;
        const r = el.getBoundingClientRect();
        const own = getComputedStyle(el).overflowX;
        const wider = el.scrollWidth > el.clientWidth + 1 && !['auto', 'scroll'].includes(own) && el.tagName !== 'IMG';
        if (wider || r.right > W + 1) out.push(`${el.tagName.toLowerCase()}: ${el.innerText.slice(0, 50)}`);
    }
    return out.slice(0, 20);
}"""

#: Code cells whose source is on the page (not removed, not folded) without the teaching tag.
VISIBLE_CODE_JS = r"""() => Array.from(document.querySelectorAll('div.cell'))
    .filter(c => !c.classList.contains('tag_teaching'))
    .filter(c => Array.from(c.querySelectorAll('.cell_input')).some(
        i => !i.closest('details:not([open])') && i.getClientRects().length > 0 && i.innerText.trim()))
    .map(c => (c.querySelector('.cell_input').innerText || '').slice(0, 60))"""

#: Figures without their own caption, captions on something that is not a figure's image, and tables
#: without a caption.
CAPTION_JS = r"""() => {
    const out = [];
    for (const f of document.querySelectorAll('article figure')) {
        const caps = f.querySelectorAll(':scope > figcaption, :scope figcaption');
        if (caps.length !== 1) out.push(`figure with ${caps.length} captions`);
        if (f.querySelector('table')) out.push(`a figure caption on a table: ${f.innerText.slice(0, 60)}`);
        if (!f.querySelector('img, svg')) out.push(`a figure without an image: ${f.innerText.slice(0, 60)}`);
    }
    for (const t of document.querySelectorAll('article table')) {
        // a table in an API docstring (a module's or a member's, from the package's source) has no caption of its own
        if (t.closest('.highlight, .linenodiv, dl.field-list, dl.py dd, section[id^="module-"]')) continue;
        const own = t.querySelector(':scope > caption');
        if (!own || !own.innerText.trim()) out.push(`table without a caption: ${t.innerText.slice(0, 60)}`);
    }
    for (const img of document.querySelectorAll('article .cell_output img')) {
        if (!img.closest('figure')) out.push(`an output figure without a caption`);
    }
    return out;
}"""

#: Displayed equations wider than the column they sit in.
EQUATION_JS = r"""() => Array.from(document.querySelectorAll('mjx-container[display="true"]'))
    .filter(c => c.getClientRects().length)
    .filter(c => {
        const m = c.querySelector('mjx-math');
        const box = c.parentElement.getBoundingClientRect();
        return m && (m.getBoundingClientRect().width > box.width + 1 || c.scrollWidth > c.clientWidth + 1);
    })
    .map(c => (c.closest('.math') || c).getAttribute('id') || c.innerText.replace(/\s+/g, '').slice(0, 40))"""


#: Displayed equations wider than their box that do not scroll inside it.
EQUATION_CUT_JS = r"""() => Array.from(document.querySelectorAll('mjx-container[display="true"]'))
    .filter(c => c.getClientRects().length && c.scrollWidth > c.clientWidth + 1)
    .filter(c => !['auto', 'scroll'].includes(getComputedStyle(c).overflowX))
    .map(c => c.innerText.replace(/\s+/g, '').slice(0, 40))"""


#: Table header cells hidden under another element (e.g. a sticky sidebar over a full-width table) once
#: the table is scrolled to the top of the window; a cell scrolled out of its own scroll box is not hidden.
COVERED_JS = r"""() => { const out = [];
  for (const t of Array.from(document.querySelectorAll('table.sd-table'))) {
    const r0 = t.getBoundingClientRect(); window.scrollTo(0, window.scrollY + r0.top - 120);
    const box = (t.closest('.sd-table-wrap') || t).getBoundingClientRect();
    for (const th of Array.from(t.querySelectorAll('thead th'))) {
      const r = th.getBoundingClientRect(); if (!r.width) continue;
      const x = r.left + r.width / 2, y = r.top + Math.min(r.height / 2, 10);
      if (x < Math.max(0, box.left) || x > Math.min(window.innerWidth, box.right) || y < 0 || y > window.innerHeight)
        continue;
      const e = document.elementFromPoint(x, y);
      if (!e || !(e === th || th.contains(e)))
        out.push((t.caption ? t.caption.innerText.slice(0, 40) : '') + ': "' + th.innerText.slice(0, 30) + '" under '
                 + (e ? e.tagName.toLowerCase() + '.' + String(e.className).split(' ')[0] : 'nothing'));
    } }
  window.scrollTo(0, 0);
  return out; }"""


def _reading_checks(page, rel):
    problems = [f"{rel}: a word broken across lines: {w!r}" for w in page.evaluate(BROKEN_WORDS_JS)]
    problems += [f"{rel}: a table header hidden: {c}" for c in page.evaluate(COVERED_JS)]
    problems += [f"{rel}: text overflows its box: {o}" for o in page.evaluate(OVERFLOW_TEXT_JS)]
    problems += [f"{rel}: code cell shown without the teaching tag: {c!r}" for c in page.evaluate(VISIBLE_CODE_JS)]
    problems += [f"{rel}: a word of the project's history: {h!r}" for h in page.evaluate(HISTORY_JS)]
    problems += [f"{rel}: {c}" for c in page.evaluate(CAPTION_JS)]
    if not rel.startswith("book/api/"):
        problems += [f"{rel}: displayed equation wider than the column: {e!r}" for e in page.evaluate(EQUATION_JS)]
    else:  # the API pages' equations come from the package's docstrings: a wide one must scroll, never be cut
        problems += [f"{rel}: displayed equation cut at the column's edge: {e!r}"
                     for e in page.evaluate(EQUATION_CUT_JS)]
    return problems


def test_scorecard_page_lists_claims(browser, site):
    page = browser.new_page(viewport=VIEWPORT)
    page.goto(urljoin(site, "notebooks/08_scorecard.html"), wait_until="load")
    rows = page.locator("table.scorecard tbody tr").count()
    verdicts = page.evaluate("""() => Array.from(document.querySelectorAll('table.scorecard tbody tr'))
        .map(r => r.children[4].innerText.trim())""")
    text = page.inner_text("body")
    page.close()
    from seadesign.book import claims

    assert rows >= 15
    assert set(verdicts) <= set(claims.VERDICTS), verdicts
    assert "synthetic" in text.lower()
    for c in claims.CLAIMS:
        if not isinstance(c.value, bool):
            assert f"{c.value:g}" in text, f"the paper's value of {c.key} is not on the scorecard page"
