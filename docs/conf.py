"""Sphinx configuration of the arso-bench documentation.

Built from the repository root against the installed package (not the checkout):

    python -P -m sphinx -W --keep-going -b html docs docs/_build/html

Nothing is fetched at build time or when a page is read: no intersphinx, no remote images,
MathJax served from the build itself.
"""
import sys
from pathlib import Path

import arso_bench

try:  # the installed layout: the plugin folders live inside the arso_bench namespace
    import arso_bench.optimizers  # noqa: F401
    import arso_bench.problems  # noqa: F401
except ImportError as exc:
    raise RuntimeError(
        f"arso_bench was imported from {Path(arso_bench.__file__).parent}, which lacks the "
        "installed plugin packages: install the package (pip install \".[docs]\") and build "
        "with python -P, which keeps the checkout off sys.path") from exc

# The local extensions only; the package itself comes from the environment.
sys.path.insert(0, str(Path(__file__).parent / "_ext"))

project = "arso-bench"
author = "the arso-bench authors"
copyright = "the arso-bench authors, MIT licence"
release = arso_bench.__version__
version = release

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "numpydoc",
    "arso_docs",
    "sphinx-mathjax-offline",  # MathJax shipped with the pages: nothing is fetched to read them
]

smartquotes = False  # option names such as --check stay two hyphens
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "Thumbs.db", ".DS_Store"]

# MyST: dollar maths for the few formulas, headings anchored for links within a page.
myst_enable_extensions = ["dollarmath", "deflist"]
myst_heading_anchors = 3

# autodoc + numpydoc: the curated public API of arso_bench.__all__ (api.rst).
autodoc_member_order = "bysource"
autodoc_typehints = "signature"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False

html_theme = "alabaster"
html_title = f"arso-bench {release}"
html_static_path = []
html_theme_options = {"description": "explicit integration operators for real-time simulation",
                      "fixed_sidebar": False}
