"""The report in a real browser: headless Chromium loads it from a file:// path, every
plot renders (a non-empty SVG), the console has no errors, and a screenshot is saved to
results/test-artifacts/ (printed; `pytest -s` shows it)."""

from __future__ import annotations

import time
from pathlib import Path

from browser import browser_or_skip
from conftest import make_run, make_study

from shearer.report import write_report

ARTIFACTS = Path(__file__).resolve().parents[2] / "results" / "test-artifacts"


def test_report_renders_in_headless_chromium(tmp_path):
    make_run(tmp_path / "run", duration=4.0, dt=1e-3)
    make_study(tmp_path / "study")
    path = write_report(tmp_path)
    driver = browser_or_skip()
    try:
        driver.set_page_load_timeout(30)
        driver.get(path.resolve().as_uri())
        ids = driver.execute_script(
            "return Array.from(document.querySelectorAll('div.plot')).map(d => d.id)")
        assert len(ids) == driver.execute_script("return window.shearerReport.count") > 10
        # scroll each plot into view (they draw lazily) and wait for its SVG
        for fid in ids:
            driver.execute_script("document.getElementById(arguments[0]).scrollIntoView()", fid)
        deadline = time.monotonic() + 20
        drawn = []
        while time.monotonic() < deadline:
            drawn = driver.execute_script("""
                return Array.from(document.querySelectorAll('div.plot')).map(d => {
                  const svg = d.querySelector('svg.main-svg');
                  return !!svg && svg.querySelectorAll('path').length > 0
                         && d.querySelectorAll('.scatterlayer .trace').length > 0; });""")
            if all(drawn):
                break
            time.sleep(0.2)
        missing = [i for i, ok in zip(ids, drawn, strict=True) if not ok]
        assert not missing, f"plots not rendered: {missing}"
        driver.execute_script("window.scrollTo(0, 0)")
        ARTIFACTS.mkdir(parents=True, exist_ok=True)
        shot = ARTIFACTS / "report.png"
        assert driver.save_screenshot(str(shot)) and shot.stat().st_size > 10_000
        print(f"\nscreenshot: {shot}")
        errors = [e for e in driver.get_log("browser") if e.get("level") == "SEVERE"]
        assert not errors, errors
        # the hostile preset name is on the page as text, not run as script
        assert "<script>alert(1)</script>" in driver.find_element("tag name", "body").text
    finally:
        driver.quit()
