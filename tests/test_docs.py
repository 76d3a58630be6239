"""The course website builds offline with warnings as errors, and works in a real browser.

The site is built once per session (``sphinx-build -E -W``, FAST mode, executing only
``05_q_learning``, the notebook with figures, formulas and an animation; the other lecture
pages are rendered from their sources), then served on 127.0.0.1 and opened in headless
Chromium (Debian's ``chromium``, driven by Playwright). Every request that would leave the
machine is blocked and counted as a failure. Screenshots go to ``docs/_build/screenshots/``.
"""

import contextlib
import functools
import html.parser
import http.server
import os
import pathlib
import shutil
import subprocess
import sys
import threading
import urllib.parse

import pytest

DOCS_EXTRA = 'the course website\'s build: pip install ".[docs]" (everything CI runs: ".[ci]")'
for module in ("sphinx", "myst_nb", "pydata_sphinx_theme", "numpydoc", "sphinx-mathjax-offline"):
    pytest.importorskip(module, reason=f"{module}: {DOCS_EXTRA}")
playwright_api = pytest.importorskip(
    "playwright.sync_api", reason='playwright (the browser test): pip install ".[ci]"'
)

ROOT = pathlib.Path(__file__).resolve().parents[1]
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
SCREENSHOTS = ROOT / "docs" / "_build" / "screenshots"
EXECUTED = "05_q_learning"

pytestmark = pytest.mark.xdist_group("docs")  # one worker builds the site, once

needs_chromium = pytest.mark.skipif(
    CHROMIUM is None, reason="no chromium on PATH (Debian: apt-get install chromium)"
)


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> pathlib.Path:
    out = tmp_path_factory.mktemp("site") / "html"
    env = {**os.environ, "TINYRL_FAST": "1", "TINYRL_DOCS_EXECUTE": EXECUTED}
    result = subprocess.run(
        [sys.executable, "-m", "sphinx", "-E", "-W", "--keep-going", "-q", "docs", str(out)],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
    )
    assert result.returncode == 0, f"sphinx-build failed:\n{result.stderr[-5000:]}"
    return out


@contextlib.contextmanager
def serve(folder: pathlib.Path):
    """Serve ``folder`` on 127.0.0.1 (a free port) in a thread; yields the base URL."""

    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args):
            pass

    handler = functools.partial(Quiet, directory=str(folder))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}/"
    finally:
        server.shutdown()
        server.server_close()


@contextlib.contextmanager
def browser():
    with playwright_api.sync_playwright() as p:
        chromium = p.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
        try:
            yield chromium
        finally:
            chromium.close()


def visit(chromium, base: str, path: str, screenshot: pathlib.Path | None = None) -> dict:
    """Open ``base + path``; return its problems and what the checks below look at.

    Problems: console errors, uncaught page errors, failed requests (a broken image's 404)
    and every request to a host other than 127.0.0.1 (blocked).
    """
    problems, external = [], []
    context = chromium.new_context(viewport={"width": 1280, "height": 900})
    page = context.new_page()

    def route(r):
        host = urllib.parse.urlparse(r.request.url).hostname
        if r.request.url.startswith(("data:", "blob:")) or host == "127.0.0.1":
            r.continue_()
        else:
            external.append(r.request.url)
            r.abort()

    page.route("**/*", route)
    page.on("console", lambda m: m.type == "error" and problems.append(f"console: {m.text}"))
    page.on("pageerror", lambda e: problems.append(f"page error: {e}"))
    page.on("requestfailed", lambda r: problems.append(f"request failed: {r.url}"))
    page.on(
        "response",
        lambda r: r.status >= 400 and problems.append(f"HTTP {r.status}: {r.url}"),
    )
    page.goto(base + path, wait_until="networkidle")
    page.wait_for_timeout(300)  # MathJax typesets after load
    images = page.eval_on_selector_all(
        "img",
        "els => els.map(e => ({src: e.getAttribute('src') || '', ok: e.complete && "
        "e.naturalWidth > 0, animation: !!e.closest('.animation')}))",
    )
    found = {
        "buttons": page.locator(".animation .anim-buttons button").count(),
        "math": page.locator("mjx-container").count(),
        "title": page.title(),
    }
    if screenshot is not None:
        screenshot.parent.mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(screenshot), full_page=False)
    context.close()
    broken = [i["src"][:80] for i in images if not i["ok"]]
    problems += [f"broken image: {src}" for src in broken]
    problems += [f"external request: {url}" for url in external]
    return {"problems": problems, "images": images, **found}


class Links(html.parser.HTMLParser):
    """The href and src values of one HTML page, and the ids it defines."""

    def __init__(self):
        super().__init__()
        self.targets, self.ids = [], set()

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if attrs.get("id"):
            self.ids.add(attrs["id"])
        for key in ("href", "src"):
            if attrs.get(key) and not (tag == "a" and key == "src"):
                self.targets.append(attrs[key])


def broken_links(folder: pathlib.Path) -> list[str]:
    """Every internal link of every page whose file (or, for ``page#id``, id) is missing."""
    parsed = {}
    for page in folder.rglob("*.html"):
        if "_static" in page.relative_to(folder).parts:
            continue  # the theme's template fragments, not pages
        links = Links()
        links.feed(page.read_text(encoding="utf-8", errors="replace"))
        parsed[page] = links
    broken = []
    for page, links in parsed.items():
        for target in links.targets:
            url = urllib.parse.urlparse(target)
            if url.scheme or url.netloc or target.startswith(("mailto:", "javascript:")):
                continue  # external: the browser checks that none is fetched
            path = (page.parent / urllib.parse.unquote(url.path)).resolve() if url.path else page
            if path.is_dir():
                path = path / "index.html"
            if not path.exists():
                broken.append(f"{page.relative_to(folder)}: {target}")
            elif url.fragment and path.suffix == ".html" and path in parsed:
                if url.fragment not in parsed[path].ids:
                    broken.append(f"{page.relative_to(folder)}: {target} (no such id)")
    return broken


def test_every_internal_link_resolves(site):
    assert (site / "index.html").exists() and (site / "course" / f"{EXECUTED}.html").exists()
    assert broken_links(site) == []


def test_the_build_copies_every_lecture_with_its_exercise(site):
    lectures = sorted(p.stem for p in (ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb"))
    built = sorted(p.stem for p in (site / "course").glob("*.html"))
    assert built == lectures
    page = (site / "course" / f"{EXECUTED}.html").read_text(encoding="utf-8")
    assert f"tinyrl grade exercises/{EXECUTED}.ipynb" in page
    assert any(site.joinpath("_downloads").rglob(f"{EXECUTED}.ipynb"))


def test_every_exercise_is_a_download_of_its_lecture(site):
    # exercise 41 (lecture 4's analysis exercise) once had no link: only NN_ matched NN_
    downloads = {p.name for p in site.joinpath("_downloads").rglob("*.ipynb")}
    exercises = {p.name for p in (ROOT / "exercises").glob("[0-9][0-9]_*.ipynb")}
    assert exercises <= downloads, sorted(exercises - downloads)
    page = (site / "course" / "04_mdps.html").read_text(encoding="utf-8")
    assert "tinyrl grade exercises/41_policy_regimes.ipynb" in page


@needs_chromium
def test_pages_load_offline_with_figures_math_and_the_animation(site):
    pages = {
        "index": "index.html",
        "notebook": f"course/{EXECUTED}.html",
        "api": "api/agents.html",
    }
    with serve(site) as base, browser() as chromium:
        seen = {name: visit(chromium, base, path, SCREENSHOTS / f"{name}.png")
                for name, path in pages.items()}  # fmt: skip
    for name, result in seen.items():
        assert result["problems"] == [], f"{name}: {result['problems']}"
    notebook = seen["notebook"]
    pngs = [i for i in notebook["images"] if i["src"].endswith(".png")]
    assert len(pngs) >= 5  # the notebook's figures, as PNG files
    assert notebook["buttons"] == 9  # matplotlib's player, with its icons as Unicode
    assert any(i["animation"] and i["ok"] for i in notebook["images"])  # a frame is shown
    assert notebook["math"] > 0  # MathJax, from the site's own copy, typeset the formulas
    assert "History" in seen["api"]["title"] or "agents" in seen["api"]["title"]


@needs_chromium
def test_the_browser_check_catches_a_broken_image_a_console_error_and_a_cdn(tmp_path):
    (tmp_path / "index.html").write_text(
        "<html><head><title>broken</title>"
        '<link rel="stylesheet" href="https://cdn.example.org/x.css"></head>'
        '<body><img src="missing.png"><script>console.error("boom")</script></body></html>'
    )
    with serve(tmp_path) as base, browser() as chromium:
        problems = visit(chromium, base, "index.html")["problems"]
    text = "\n".join(problems)
    assert "broken image: missing.png" in text
    assert "console: boom" in text
    assert "external request: https://cdn.example.org/x.css" in text
    (tmp_path / "index.html").write_text('<a href="gone.html">x</a><a href="#nowhere">y</a>')
    assert broken_links(tmp_path) == ["index.html: gone.html", "index.html: #nowhere (no such id)"]
