"""The documentation site: builds with warnings as errors, has its pages, renders in a browser."""
from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "docs"))

import capi  # noqa: E402  (docs/capi.py: the C API page generator)


def _chromium() -> str | None:
    for name in ("chromium", "chromium-browser", "google-chrome", "chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


def test_capi_documents_every_public_function_of_the_header():
    """Every prototype of helisim.h appears as a c:function entry (and nothing is invented)."""
    header = (ROOT / "csrc" / "include" / "helisim.h").read_text()
    flat = re.sub(r"/\*.*?\*/", " ", header, flags=re.S)
    protos = set(re.findall(r"\b(hs_\w+)\s*\([^;{]*\)\s*;", flat))
    items = capi.parse(header)
    funcs = {re.search(r"(hs_\w+)\s*\(", it.name).group(1) for it in items if it.kind == "function"}
    assert funcs == protos
    types = {it.name for it in items if it.kind == "type"}
    assert {"hs_model_t", "hs_params_t", "hs_input_t", "hs_trim_result_t"} <= types
    docs = {it.name: " ".join(it.doc) for it in items}
    assert "explanation of a status code" in docs["const char *hs_strerror(int status)"]


def test_capi_text_is_escaped_for_rst():
    assert capi._rst_text("a *b* `c` |d| e_f") == r"a \*b\* \`c\` \|d\| e\_f"


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    pytest.importorskip("sphinx", reason="the docs extra is not installed: pip install '.[docs]'")
    pytest.importorskip("myst_nb", reason="the docs extra is not installed: pip install '.[docs]'")
    pytest.importorskip("numpydoc", reason="the docs extra is not installed: pip install '.[docs]'")
    out = tmp_path_factory.mktemp("html")
    proc = subprocess.run([sys.executable, str(ROOT / "tools" / "build_docs.py"), "--out", str(out)],
                          capture_output=True, text=True)
    assert proc.returncode == 0, (proc.stdout[-3000:] + proc.stderr[-6000:])
    return out


@pytest.mark.slow
def test_docs_build_with_warnings_as_errors_and_have_the_pages(site):
    for page in ("index.html", "install.html", "quickstart.html", "model.html", "api.html",
                 "_generated/c_api.html", "_generated/notebooks/01_rigid_body.html",
                 "_generated/notebooks/03_trim_and_linear_models.html"):
        assert (site / page).is_file(), page
    api = (site / "api.html").read_text()
    for name in ("helisim.Helicopter", "helisim.trim", "helisim.simulate", "helisim.LinearModel.to_statespace"):
        assert f'id="{name}"' in api, name
    capi_html = (site / "_generated" / "c_api.html").read_text()
    assert 'id="c.hs_derivative"' in capi_html and 'id="c.hs_trim"' in capi_html
    assert "Departures from the paper" in (site / "model.html").read_text()
    nb = (site / "_generated" / "notebooks" / "01_rigid_body.html").read_text()
    assert "<img" in nb  # executed: the plots are there
    quick = (site / "quickstart.html").read_text()
    assert "<table" in quick and "<img" in quick


def _equation_ranges(html: str) -> set[int]:
    covered: set[int] = set()
    for a, b in re.findall(r"<td>(?:<p>)?(\d+)(?:-(\d+))?(?:</p>)?</td>", html):
        covered.update(range(int(a), int(b or a) + 1))
    return covered


@pytest.mark.slow
def test_model_page_maps_every_equation(site):
    covered = _equation_ranges((site / "model.html").read_text())
    assert set(range(1, 84)) <= covered, sorted(set(range(1, 84)) - covered)


@pytest.mark.slow
def test_a_page_renders_in_headless_chromium(site, tmp_path):
    """Headless Chromium loads the quick start, runs its scripts and lays it out:
    the DOM it dumps has the page title and the rendered table, and its screenshot
    is not blank."""
    browser = _chromium()
    if browser is None:
        pytest.skip("chromium is not installed (Debian: apt-get install -y chromium); "
                    "the docs build itself was checked")
    page = (site / "quickstart.html").as_uri()
    flags = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
             f"--user-data-dir={tmp_path / 'profile'}"]
    dom = subprocess.run([browser, *flags, "--dump-dom", page], capture_output=True, text=True,
                         timeout=120)
    assert dom.returncode == 0, dom.stderr[-2000:]
    assert "<title>Quick start" in dom.stdout and "<table" in dom.stdout
    shot = tmp_path / "shot.png"
    proc = subprocess.run([browser, *flags, f"--screenshot={shot}", "--window-size=1200,900", page],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0 and shot.is_file(), proc.stderr[-2000:]
    from matplotlib.image import imread

    img = imread(shot)
    assert img.shape[0] == 900 and img.shape[1] == 1200
    # a blank page is one colour; a rendered one has text (dark pixels) on the background
    grey = img[..., :3].mean(axis=2)
    assert grey.std() > 0.05 and (grey < 0.5).mean() > 0.005
