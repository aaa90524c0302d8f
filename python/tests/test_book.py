"""The manual (docs/book, mdBook) tested like code: it builds without a warning, every internal
link and anchor of the rendered pages resolves, the code blocks marked to run do run, the
generated pages are current, and two pages render in headless Chromium with their equations laid
out as mathematics (KaTeX's HTML, pre-rendered by mdbook-katex), not as a line of letters."""

import html.parser
import json
import os
import pathlib
import re
import shutil
import subprocess
import sys
import urllib.parse

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
BOOK = ROOT / "docs" / "book"
MDBOOK_VERSION = "0.5.4"  # scripts/setup_book.sh and build_fmu/book.rs pin the same


def mdbook():
    """The pinned mdBook: $MDBOOK, on PATH or in cargo's bin directory (as build_fmu looks)."""
    candidates = [os.environ.get("MDBOOK"), shutil.which("mdbook"),
                  str(pathlib.Path(os.environ.get("CARGO_HOME", pathlib.Path.home() / ".cargo")) / "bin" / "mdbook")]
    seen = []
    for exe in filter(None, candidates):
        if pathlib.Path(exe).is_file():
            version = subprocess.run([exe, "--version"], capture_output=True, text=True).stdout.strip()
            if version == f"mdbook v{MDBOOK_VERSION}":
                return exe
            seen.append(f"{exe} is {version}")
    pytest.fail(f"mdBook {MDBOOK_VERSION} is not installed ({'; '.join(seen) or 'none found'}): "
                "run scripts/setup_book.sh")


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    out = tmp_path_factory.mktemp("book")
    # mdBook runs the equations' preprocessor, mdbook-katex, by name: from cargo's bin directory
    # too, where scripts/setup_book.sh installs it.
    cargo_bin = pathlib.Path(os.environ.get("CARGO_HOME", pathlib.Path.home() / ".cargo")) / "bin"
    env = dict(os.environ, PATH=f"{cargo_bin}{os.pathsep}{os.environ.get('PATH', '')}")
    run = subprocess.run([mdbook(), "build", str(BOOK), "--dest-dir", str(out)], capture_output=True, text=True,
                         timeout=300, env=env)
    log = run.stdout + run.stderr
    assert run.returncode == 0, log
    complaints = [line for line in log.splitlines() if "WARN" in line or "ERROR" in line]
    assert not complaints, "mdbook warned:\n" + "\n".join(complaints)
    return out


class Page(html.parser.HTMLParser):
    """The ids of a page and the links (href, src) it makes."""

    def __init__(self):
        super().__init__()
        self.ids, self.links = set(), []

    def handle_starttag(self, tag, attrs):
        for name, value in attrs:
            if name in ("id", "name") and value:
                self.ids.add(value)
            if name in ("href", "src") and value is not None:
                self.links.append(value)


def parse(path):
    page = Page()
    page.feed(path.read_text(encoding="utf-8"))
    return page


def test_every_internal_link_and_anchor_of_the_rendered_book_resolves(built):
    pages = {p: parse(p) for p in built.rglob("*.html") if p.name != "404.html"}  # 404 uses site-absolute paths
    assert len(pages) >= 10, sorted(p.name for p in pages)
    broken, checked = [], 0
    for page, parsed in pages.items():
        for link in parsed.links:
            url = urllib.parse.urlsplit(link)
            if url.scheme or link.startswith("//"):
                continue  # external: no network here; listed below
            target = page if not url.path else (page.parent / urllib.parse.unquote(url.path)).resolve()
            checked += 1
            if not target.is_relative_to(built.resolve()) or not target.exists():
                broken.append(f"{page.relative_to(built)}: {link} (no file)")
                continue
            if url.fragment and target.suffix == ".html":
                ids = pages[target].ids if target in pages else parse(target).ids
                if urllib.parse.unquote(url.fragment) not in ids:
                    broken.append(f"{page.relative_to(built)}: {link} (no anchor)")
    assert not broken, "\n".join(broken)
    assert checked > 300, checked


def test_no_page_loads_anything_from_the_network(built):
    """Equations, fonts and scripts are all local: the book reads offline."""
    for page in built.glob("*.html"):
        for tag in re.findall(r"<(?:script|link|img)\b[^>]*>", page.read_text(encoding="utf-8")):
            assert "http://" not in tag and "https://" not in tag, f"{page.name}: {tag}"


def test_links_of_the_markdown_sources_resolve():
    """README.md and the chapters link to files that exist (the rendered check covers anchors)."""
    broken = []
    for md in [ROOT / "README.md", *sorted((BOOK / "src").glob("*.md"))]:
        text = re.sub(r"```.*?```", "", md.read_text(encoding="utf-8"), flags=re.S)
        for target in re.findall(r"\]\(([^)\s]+)\)", text):
            path = urllib.parse.urlsplit(target).path
            if urllib.parse.urlsplit(target).scheme or not path:
                continue
            if not (md.parent / path).exists():
                broken.append(f"{md.relative_to(ROOT)}: {target}")
    assert not broken, "\n".join(broken)


MARKER = re.compile(r"<!-- book-test: (\w+)(?:, lines? (\d+)(?:-(\d+))?)?[^>]*-->\s*\n```(\w+)\n(.*?)\n```", re.S)


def marked_blocks():
    blocks = []
    for md in [ROOT / "README.md", *sorted((BOOK / "src").glob("*.md"))]:
        for m in MARKER.finditer(md.read_text(encoding="utf-8")):
            kind, first, last, lang, code = m.groups()
            lines = code.split("\n")
            if first:
                lines = lines[int(first) - 1:int(last or first)]
            blocks.append((f"{md.relative_to(ROOT)}:{kind}:{first or 'all'}", kind, lang, "\n".join(lines)))
    return blocks


def test_the_quick_starts_are_marked_to_run():
    kinds = [(where.split(":")[0], kind) for where, kind, _, _ in marked_blocks()]
    assert ("README.md", "python") in kinds and ("README.md", "sh") in kinds, kinds
    assert ("docs/book/src/using.md", "python") in kinds and ("docs/book/src/using.md", "sh") in kinds, kinds


@pytest.mark.parametrize("where,kind,lang,code", marked_blocks(), ids=[b[0] for b in marked_blocks()])
def test_marked_code_block_runs(where, kind, lang, code, fmu_path):
    assert kind == lang or (kind, lang) == ("sh", "sh"), f"{where}: marked {kind}, fenced {lang}"
    env = dict(os.environ, MPLBACKEND="Agg")
    # The blocks say `.venv/bin/python`; the test runs them with the interpreter that runs it.
    if kind == "python":
        run = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=600,
                             env=env)
    else:
        env["PATH"] = f"{pathlib.Path(sys.executable).parent}{os.pathsep}{env['PATH']}"
        run = subprocess.run(["bash", "-euo", "pipefail", "-c", code], cwd=ROOT, capture_output=True, text=True,
                             timeout=900, env=env)
    assert run.returncode == 0, f"{where}:\n{code}\n--- stdout\n{run.stdout[-3000:]}\n--- stderr\n{run.stderr[-3000:]}"
    assert run.stdout.strip(), f"{where} printed nothing"


def test_generated_sources_are_the_commands_output():
    """The book's generated parts are written by build_fmu (variables: a Rust test compares them
    with the variable table); the main job's figures must be what the main job printed in this
    run (test.sh runs build_fmu before these tests)."""
    figures = (BOOK / "src" / "generated" / "main_job.txt").read_text()
    csv = dict(line.split(",") for line in (ROOT / "out" / "startup_figures.csv").read_text().split()[1:])
    speed = float(csv["shaft_speed"])
    row = next(line for line in figures.splitlines() if line.startswith("steady shaft speed"))
    assert abs(float(row.split()[-4]) - speed) < 5e-5, (row, speed)


MEASURE = r"""
<script>
// Layout of the equations as the browser drew them (run by --dump-dom after load), read from
// KaTeX's HTML: a fraction is .mfrac, its rows (denominator, rule, numerator) the spans of its
// .vlist; a script is .msupsub after its base; a matrix .mtable between its fences .mopen and
// .mclose inside one .minner; an accent .accent, its base and its .accent-body.
window.addEventListener('load', () => {
  const r = e => e.getBoundingClientRect();
  const mid = e => (r(e).top + r(e).bottom) / 2;
  const rows = v => [...v.querySelectorAll(':scope > .vlist-t > .vlist-r > .vlist > span')]
    .map(s => s.lastElementChild).filter(x => x && !x.classList.contains('pstrut'));
  const out = {math: 0, empty: 0, display: 0, raw: 0, fractions: 0, stacked: 0, scripts: 0, lowered: 0,
               matrices: 0, fenced: 0, accents: 0, above: 0, fonts: [], failed: []};
  for (const m of document.querySelectorAll('.katex')) {
    out.math++;
    const h = m.querySelector('.katex-html');
    if (!h || r(h).width < 1 || r(h).height < 1) out.empty++;
    if (m.parentElement.classList.contains('katex-display')) out.display++;
  }
  // TeX left as text: a backslash command or a dollar sign outside code.
  const walker = document.createTreeWalker(document.querySelector('main'), NodeFilter.SHOW_TEXT);
  for (let n = walker.nextNode(); n; n = walker.nextNode()) {
    if (!n.parentElement.closest('code, pre, .katex-mathml') && /\\[a-zA-Z]+|\$/.test(n.textContent)) out.raw++;
  }
  for (const f of document.querySelectorAll('.katex-html .mfrac')) {
    out.fractions++;
    const [den, line, num] = rows(f);
    if (mid(num) < mid(line) && mid(line) < mid(den)) out.stacked++;
  }
  for (const s of document.querySelectorAll('.katex-html .msupsub')) {
    out.scripts++;
    if (rows(s).some(x => r(x).bottom > r(s.previousElementSibling).bottom + 0.5)) out.lowered++;
  }
  for (const t of document.querySelectorAll('.katex-html .minner .mtable')) {
    out.matrices++;
    const inner = t.closest('.minner');
    const cells = [...t.querySelectorAll('.mord')].map(r);
    const height = Math.max(...cells.map(c => c.bottom)) - Math.min(...cells.map(c => c.top));
    const fences = [...inner.children].filter(c => c.matches('.mopen, .mclose'));
    // A tall fence is an SVG of KaTeX's (its glyphs stop at a few rows).
    if (fences.length === 2 && fences.every(f => r(f.querySelector('svg') || f).height >= 0.9 * height)) out.fenced++;
  }
  // A mark's ink, from its font's glyph metrics: above the base letter's ink, and large enough
  // to see (its box is the base's line box, so the box alone cannot tell).
  const ctx = document.createElement('canvas').getContext('2d');
  const ink = e => { ctx.font = getComputedStyle(e).font; return ctx.measureText(e.textContent); };
  for (const a of document.querySelectorAll('.katex-html .accent')) {
    out.accents++;
    const [base, body] = rows(a);
    const mark = body && body.querySelector('.mord');
    if (!base || !mark) continue;
    const [b, m] = [ink(base), ink(mark)];
    const size = parseFloat(getComputedStyle(mark).fontSize);
    const width = m.actualBoundingBoxLeft + m.actualBoundingBoxRight;
    const height = m.actualBoundingBoxAscent + m.actualBoundingBoxDescent;
    // TeX's dot is about 0.15 em square (3 px at the 19 px of inline math).
    // KaTeX raises the mark over a tall base: the two boxes' offset (same font, same line box).
    const lift = r(base).top - r(mark).top;
    if (lift - m.actualBoundingBoxDescent > b.actualBoundingBoxAscent && width >= 0.12 * size && height >= 0.12 * size) {
      out.above++;
    }
  }
  for (const face of document.fonts) {
    if (face.status === 'loaded') out.fonts.push(face.family.replace(/"/g, ''));
    if (face.status === 'error') out.failed.push(face.family);
  }
  const pre = document.createElement('pre');
  pre.id = 'layout';
  pre.textContent = JSON.stringify(out);
  document.body.appendChild(pre);
});
</script>
"""


@pytest.mark.parametrize("page", ["model.html", "performance.html"])
def test_page_renders_in_headless_chromium(built, page, chromium):
    import matplotlib.image
    shot = ROOT / "out" / f"book-{page.replace('.html', '.png')}"
    shot.parent.mkdir(exist_ok=True)
    subprocess.run([*chromium, "--window-size=1200,2400", f"--screenshot={shot}", (built / page).as_uri()],
                   check=True, capture_output=True, timeout=120)
    pixels = matplotlib.image.imread(shot)[..., :3]
    assert pixels.shape[:2] == (2400, 1200), pixels.shape
    ink = (pixels.mean(axis=2) < 0.6).mean()  # share of dark pixels: text, figures, lines
    assert 0.01 < ink < 0.5, f"{shot}: {ink:.3%} dark pixels"
    # The equations: measured in a copy of the page with a script that records their layout.
    probe = built / f"probe-{page}"
    probe.write_text((built / page).read_text(encoding="utf-8").replace("</body>", MEASURE + "</body>"),
                     encoding="utf-8")
    dom = subprocess.run([*chromium, "--dump-dom", "--virtual-time-budget=5000", probe.as_uri()], check=True,
                         capture_output=True, text=True, timeout=120).stdout
    probe.unlink()
    layout = json.loads(html.unescape(re.search(r'<pre id="layout">(.*?)</pre>', dom, re.S).group(1)))
    assert layout["raw"] == 0 and not layout["failed"], layout
    if page == "model.html":
        assert layout["math"] >= 40 and layout["display"] >= 7 and layout["empty"] == 0, layout
        # Laid out as mathematics (as plain inline text they would sit on one line): every
        # fraction's numerator above its rule above its denominator, subscripts below their
        # base's baseline, the mass matrix's parentheses as tall as its five rows, the dots of
        # q-dot over their letters; in KaTeX's own fonts, served with the book.
        assert layout["fractions"] >= 3 and layout["stacked"] == layout["fractions"], layout
        assert layout["scripts"] >= 50 and layout["lowered"] >= 50, layout
        assert layout["matrices"] >= 1 and layout["fenced"] == layout["matrices"], layout
        assert layout["accents"] >= 20 and layout["above"] == layout["accents"], layout
        assert {"KaTeX_Main", "KaTeX_Math"} <= set(layout["fonts"]), layout["fonts"]
    else:
        assert 'src="img/work_precision.png"' in (built / page).read_text(encoding="utf-8")


def test_the_readme_is_a_front_page():
    """Issue 23: under 10,000 characters, the two commands and the fmpy quick start on it, and a
    link into each chapter of the book."""
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert len(readme) < 10_000, len(readme)
    assert "cargo run --release --bin build_fmu" in readme and "./scripts/test.sh" in readme
    chapters = re.findall(r"\]\(([\w.]+\.md)\)", (BOOK / "src" / "SUMMARY.md").read_text())
    for chapter in chapters:
        if chapter not in ("introduction.md", "changelog.md"):  # the README is the introduction
            assert f"docs/book/src/{chapter}" in readme, chapter


def prose_items(markdown):
    """The paragraphs and list items of a Markdown text, each as one string: code blocks,
    tables, headings, comments and pictures are not prose and end the item before them."""
    items, current, in_code = [], [], False
    for line in markdown.split("\n"):
        stripped = line.strip()
        fence = stripped.startswith("```")
        in_code ^= fence
        not_prose = fence or in_code or not stripped or stripped.startswith(("|", "#", "<!--", "!["))
        if (not_prose or re.match(r"\s*([-*+]|\d+\.)\s", line)) and current:
            items.append(" ".join(current))
            current = []
        if not not_prose:
            current.append(stripped)
    return items + [" ".join(current)] * bool(current)


def test_no_paragraph_or_list_item_runs_past_150_words():
    """Issue 30, item 10: the manual reads as a manual; the CHANGELOG is one of its pages."""
    sample = "One two.\n\n- three\n- four five\n```\nsix\n```\n| seven |\n"
    assert prose_items(sample) == ["One two.", "- three", "- four five"]
    sources = sorted((BOOK / "src").glob("*.md")) + [ROOT / "CHANGELOG.md"]
    long = [(len(item.split()), source.name, item[:60]) for source in sources
            for item in prose_items(source.read_text(encoding="utf-8")) if len(item.split()) > 150]
    assert not long, long


def test_included_outputs_render_whole_inside_one_code_block(built):
    """Every command output the chapters include in a text block arrives in the page as one
    block, unbroken (an include inside a list item, for instance, would spill out of it)."""
    found = 0
    for md in sorted((BOOK / "src").glob("*.md")):
        for path in re.findall(r"```text\n\{\{#include ([^}:]+)\}\}\n```", md.read_text(encoding="utf-8")):
            expected = (md.parent / path).read_text(encoding="utf-8").strip()
            page = (built / md.with_suffix(".html").name).read_text(encoding="utf-8")
            blocks = [html.unescape(b).strip() for b in re.findall(r"<pre><code[^>]*>(.*?)</code></pre>", page, re.S)]
            assert expected in blocks, f"{md.name}: {path} is not one code block of the page"
            found += 1
    assert found >= 10, found
