"""Sphinx configuration of the biqs documentation (``make docs``).

The site has four kinds of pages:

* hand-written pages in MyST Markdown (``*.md``): getting started, the user
  guide, the physics, validation, developer notes;
* generated blocks inside them, rewritten from a run and checked by the tests
  (``<!-- begin: NAME -->`` ... ``<!-- end: NAME -->``: the claims report by
  ``python -m biqs.paper.readme``, the benchmark table by ``make bench``);
* pages made at build time by the ``biqs_docs`` extension (``docs/_ext``): the
  architecture (every folder and module with its docstring) and the
  ``--help`` of every command;
* the API reference and the example gallery, generated at every build:
  ``autosummary`` walks the package from ``biqs`` (every public module and its
  ``__all__``; one page per module, documenting the objects it defines), and
  ``sphinx-gallery`` runs ``examples/plot_*.py`` and renders their figures.

``make docs`` executes the gallery; the test suite builds with
``-D plot_gallery=0`` (the examples' code without running it: the tests run
each example once on their own).
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

import biqs

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE / "_ext"))
from biqs_docs import ApiPages  # noqa: E402  (importable, so the config can be cached)

project = "biqs"
author = "biqs developers"
copyright = "the biqs developers"  # noqa: A001 (Sphinx's name)
release = biqs.__version__
version = release

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
    "biqs_docs",        # docs/_ext: templates' helpers, the CLI help and architecture directives
]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "_templates", "auto_examples/*.ipynb", "auto_examples/*.py",
                    "auto_examples/*.zip"]
templates_path = ["_templates"]

# Robust to a package being refactored: no hand-kept module list, no network.
# The pages of api/ are generated anew at every build (and git-ignored): a stub
# left from a module since moved or removed would fail the build.
shutil.rmtree(HERE / "api", ignore_errors=True)
nitpicky = False
autosummary_generate = True
autosummary_ignore_module_all = False      # a module's __all__ is its public API
autosummary_imported_members = False
autodoc_typehints = "signature"            # hints in the signature; numpydoc sections explain
autodoc_type_aliases = {"ArrayLike": "numpy.typing.ArrayLike",                 # not their expansion
                        "ForcingLike": "biqs.models.loads.forcing.ForcingLike",
                        "Load": "biqs.models.loads.Load"}     # biqs.loads re-exports it
autodoc_member_order = "bysource"
numpydoc_show_class_members = False        # members come from autodoc (no duplicates)
numpydoc_class_members_toctree = False
numpydoc_validation_checks: set[str] = set()
myst_heading_anchors = 3
myst_enable_extensions = ["dollarmath", "amsmath"]   # the physics page's equations

# The worked examples: every examples/plot_*.py, run, with its figures and output.
sphinx_gallery_conf = {
    "examples_dirs": str(HERE.parent / "examples"),
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "within_subsection_order": "FileNameSortKey",
    "download_all_examples": False,
    "remove_config_comments": True,
    "matplotlib_animations": False,
    "reset_modules": ("matplotlib",),
    "show_memory": False,
    "min_reported_time": 1,
    "abort_on_example_error": True,    # an example that fails fails `make docs`
}

html_theme = "alabaster"
html_title = f"biqs {release}"
html_theme_options = {"page_width": "1100px", "sidebar_width": "240px",
                      "description": "nonlinear dynamics of BIQS vibration isolators",
                      "fixed_sidebar": True}
html_sidebars = {"**": ["about.html", "navigation.html", "relations.html", "searchbox.html"]}
html_static_path: list[str] = []
autosummary_context = {"pages": ApiPages()}   # used by _templates/autosummary/module.rst
