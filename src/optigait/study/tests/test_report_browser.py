"""report.html as people see it: rendered by headless Chromium at a desktop and a narrow
width, every figure loads and has a caption, and nothing runs off the page."""

import html
import json
import os
import re
import subprocess
from pathlib import Path

import pytest

CHROMIUM = Path("/usr/bin/chromium")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync"]
# appended to a copy of the report: measures the laid-out page once everything has loaded
PROBE = """<script>
window.addEventListener('load', () => {
  const width = document.documentElement.clientWidth;
  const outside = [];
  for (const e of document.body.querySelectorAll('*')) {
    const r = e.getBoundingClientRect();
    if (r.width > 0 && (r.right > width + 0.5 || r.left < -0.5)) outside.push(e.tagName + ' right edge ' + Math.round(r.right));
  }
  const images = [...document.images].map(i => ({
    loaded: i.complete && i.naturalWidth > 0,
    shown_width: i.getBoundingClientRect().width,
    caption: ((i.closest('figure') || {}).querySelector ? i.closest('figure').querySelector('figcaption').textContent : ''),
  }));
  const out = document.createElement('pre');
  out.id = 'probe';
  out.textContent = JSON.stringify({width, scroll_width: document.documentElement.scrollWidth, outside, images});
  document.body.appendChild(out);
});
</script>"""


def _render(page: Path, width: int, profile: Path) -> dict:
    cmd = [str(CHROMIUM), *FLAGS, f"--user-data-dir={profile}", f"--window-size={width},900", "--virtual-time-budget=10000",
           "--dump-dom", page.as_uri()]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    found = re.search(r'<pre id="probe">(.*?)</pre>', r.stdout, re.S)
    assert found, f"Chromium gave no measurement (exit {r.returncode}): {r.stderr[-800:]}"
    return json.loads(html.unescape(found.group(1)))


@pytest.fixture(scope="module")
def report(small):
    assert small["result"].returncode == 0, small["result"].stderr
    return (small["out"] / "report.html").read_text()


@pytest.mark.parametrize("width", [1280, 760])
def test_report_renders_within_the_page_with_every_figure(report, tmp_path, width):
    if not CHROMIUM.exists():
        if os.environ.get("OPTIGAIT_REQUIRE_BROWSER"):
            pytest.fail(f"{CHROMIUM} missing (.ci/run installs the Debian package chromium)")
        pytest.skip(f"{CHROMIUM} missing")
    page = tmp_path / "report.html"
    page.write_text(report.replace("</body>", PROBE + "</body>"))
    m = _render(page, width, tmp_path / "profile")
    assert m["width"] > 0.9 * width - 40  # the window really had that width (less a scroll bar)
    assert m["outside"] == [] and m["scroll_width"] <= m["width"], m["outside"][:10]
    assert len(m["images"]) == 5  # the overview grid first, then Figs. 1-4
    assert m["images"][0]["caption"].startswith("At a glance")
    for img in m["images"]:
        assert img["loaded"] and img["shown_width"] > 0.5 * min(width, 1100) - 60
    assert all(img["caption"].startswith("Fig. ") for img in m["images"][1:])


def _significant_digits(text: str) -> int:
    mantissa = text.lstrip("-").split("e")[0].replace(".", "").lstrip("0")
    return len(mantissa)


def test_report_reads_as_text_not_as_python(report):
    assert "{'" not in report and "':" not in report  # no dict or repr of the configuration
    config = report[report.index("<h2>Configuration</h2>") : report.index("<h2>Compared")]
    assert "<td>average walking speed</td><td>1.1 m/s</td>" in config and "<td>costs</td><td>J2; J4</td>" in config
    headers = re.findall(r"<th>(.*?)</th>", report)
    assert headers and not [h for h in headers if "_" in h]  # words, not column keys
    assert "solve time (s)" in headers and "impact GRF peak (body weights)" in headers
    cells = re.findall(r"<td class='num'>(.*?)</td>", report)
    assert cells and max(_significant_digits(c) for c in cells) <= 4, cells
    made = re.search(r"<p class='made'>(.*?)</p>", report).group(1)
    assert "optigait study --config" in made and re.search(r"\d{4}-\d\d-\d\d \d\d:\d\d UTC", made)
    assert re.search(r"casadi \d", made) and re.search(r"optigait \d", made)
