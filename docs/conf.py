"""Sphinx configuration of the helisim documentation.

Build (from outside the source tree, so that the *installed* helisim is documented):

    python -m sphinx -W --keep-going -b html docs docs/_build/html

or ``python tools/build_docs.py``.  Before the build, this file generates
``_generated/c_api.rst`` from ``csrc/include/helisim.h`` (see ``capi.py``) and
copies the notebooks of ``notebooks/`` into ``_generated/notebooks/``; myst-nb
executes them (each well under two minutes).
"""
from __future__ import annotations

import shutil
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
sys.path.insert(0, str(DOCS))

import capi  # noqa: E402

import helisim  # noqa: E402  (the installed package)

GEN = DOCS / "_generated"
GEN.mkdir(exist_ok=True)
capi.write_rst(ROOT / "csrc" / "include" / "helisim.h", GEN / "c_api.rst")
(GEN / "notebooks").mkdir(exist_ok=True)
for nb in sorted((ROOT / "notebooks").glob("*.ipynb")):
    dest = GEN / "notebooks" / nb.name
    if not dest.exists() or dest.read_bytes() != nb.read_bytes():
        shutil.copyfile(nb, dest)

project = "helisim"
author = "helisim contributors"
copyright = "2026, the helisim contributors (MIT License)"
version = release = helisim.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_nb",
]
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}
exclude_patterns = ["_build", "Thumbs.db", ".DS_Store"]
root_doc = "index"

# numpydoc: no auto-generated member tables (autodoc lists members where asked)
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
autodoc_default_options = {"members": True, "undoc-members": False}
autodoc_typehints = "none"   # numpydoc docstrings carry the types

# myst-nb: execute the notebooks at build time, fail the build on an error
nb_execution_mode = "force"
nb_execution_timeout = 300
nb_execution_raise_on_error = True
nb_execution_show_tb = True
myst_enable_extensions = ["dollarmath"]

html_theme = "alabaster"
html_title = f"helisim {release}"
html_static_path: list[str] = []
