"""report.html: one self-contained page from the same document as the markdown, loaded in a
real headless browser (Debian's chromium, installed by .ci/run)."""

from __future__ import annotations

import re
import shutil
import subprocess

import pytest

from dwbopt.report.document import Column, Document, Paragraph, Table
from dwbopt.report.html import render_html

from ..helpers import run_cli

BROWSER = shutil.which("chromium") or shutil.which("chromium-browser") or shutil.which("google-chrome")


def test_the_page_holds_the_document_and_escapes_text(tmp_path):
    table = Table([Column("quantity"), Column("value", "mm", numeric=True)], [["a <b>", "1.5"]])
    doc = Document("T & c", [Paragraph("**bold** and `code`"), table])
    page = render_html(doc, tmp_path)
    assert "<strong>bold</strong>" in page and "<code>code</code>" in page
    assert "a &lt;b&gt;" in page and "<th>value [mm]</th>" in page and 'class="num">1.5' in page
    assert "http" not in page.replace('http-equiv', '')  # self-contained: nothing to fetch


@pytest.mark.skipif(BROWSER is None, reason="no headless browser installed")
def test_a_solve_report_loads_in_a_browser_with_its_tables_and_figures(tmp_path, offset):
    problem = tmp_path / "p.yaml"
    problem.write_text(f"""
name: html
start: {offset.source}
design: {{tie_rod_inner.z: [-50, 0]}}
grid: {{wheel_stroke: [-40, 0, 40], rack_stroke: [0]}}
targets:
  - {{quantity: toe_change, target: 0}}
constraints:
  - {{quantity: caster_trail, stroke: 0, min: 5}}
""")
    out = tmp_path / "out"
    assert run_cli(["solve", str(problem), "--out", str(out)])[0] == 0
    page = out / "report.html"
    pngs = sorted(p.name for p in out.glob("*.png"))
    run = subprocess.run([BROWSER, "--headless", "--no-sandbox", "--disable-gpu", "--enable-logging=stderr",
                          "--dump-dom", page.as_uri()], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr[-2000:]
    dom = run.stdout
    assert dom.count("<table") >= 4 and "What binds" in dom
    assert len(re.findall(r'<img src="data:image/png;base64,', dom)) == len(pngs) > 0
    assert "Uncaught" not in run.stderr and "CONSOLE" not in run.stderr
    shot = tmp_path / "shot.png"
    subprocess.run([BROWSER, "--headless", "--no-sandbox", "--disable-gpu", f"--screenshot={shot}",
                    "--window-size=1280,1600", page.as_uri()], capture_output=True, timeout=120)
    assert shot.stat().st_size > 10_000
