"""Sphinx configuration for the vbictl documentation.

Build with ``python -m sphinx -W --keep-going -b html docs docs/_build/html``
(``tests/test_docs.py`` does exactly that, warnings as errors).

Two pieces are generated here at configuration time, so the docs follow the code
without hand edits:

* ``_api_sections.rst`` -- the API reference's autosummary tables, one section per
  layer of DESIGN.md, built from ``vbictl.__all__`` (plus ``vbictl.plotting`` and the
  ``vbictl`` command's ``--help``), included by ``api.md``;
* ``examples/notebooks/`` -- copies of the jupytext ``py:percent`` notebooks in
  ``../notebooks``, the example gallery (myst-nb reads them; they are not executed
  here because the test suite executes them).

Both are listed in ``.gitignore``.
"""

from __future__ import annotations

import importlib
import importlib.util
import inspect
import os
import shutil
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
sys.path.insert(0, str(ROOT))

import vbictl  # noqa: E402

# -- project ------------------------------------------------------------------
project = "vbictl"
author = "the vbictl developers"
copyright = "the vbictl developers"
release = vbictl.__version__
version = ".".join(release.split(".")[:2])

# -- extensions ---------------------------------------------------------------
extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_nb",
]
# intersphinx is deliberately absent: the build must work offline (no inventory
# downloads); cross-references to numpy/control stay plain text (nitpicky is off).

source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}
# Jupytext py:percent notebooks are pages too (the example gallery). With ".py" a
# source suffix, every other .py under docs/ must be excluded below.
nb_custom_formats = {".py": ["jupytext.reads", {"fmt": "py:percent"}]}
nb_execution_mode = "off"  # the test suite executes the notebooks
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3

exclude_patterns = [
    "_build",
    "conf.py",
    "_api_sections.rst",  # included by api.md
    "_templates",
    "**/__pycache__",
    "**/.ipynb_checkpoints",
]
templates_path = ["_templates"]

# -- autodoc / autosummary / numpydoc -----------------------------------------
# Stub pages for every autosummary entry, including those in the generated (and
# therefore excluded) _api_sections.rst, which autosummary would not scan by itself.
autosummary_generate = sorted({"_api_sections.rst"} | {
    str(p.relative_to(DOCS)) for p in DOCS.rglob("*")
    if p.suffix in (".md", ".rst")
    and not {"_build", "_templates", "generated"} & set(p.relative_to(DOCS).parts)})
autosummary_imported_members = True
autodoc_default_options = {"members": True, "show-inheritance": True}
autodoc_typehints = "none"  # the numpydoc "Parameters" sections carry the types and units
autodoc_member_order = "bysource"
numpydoc_show_class_members = False  # the class template lists the members itself
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False

# -- HTML -----------------------------------------------------------------------
html_theme = "pydata_sphinx_theme"
html_title = f"vbictl {release}"
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
}
html_static_path = ["_static"]
html_css_files = ["vbictl.css"]
# The API page lists every name itself; its left sidebar would repeat ~100 stub titles.
html_sidebars = {"api": []}
nitpicky = False


# -- the example gallery: ../notebooks/*.py -> examples/notebooks/ ------------
def _sync_notebooks() -> None:
    """Copy the notebook sources next to the gallery index, only when changed
    (so incremental builds stay incremental); drop copies of removed notebooks."""
    src_dir, dst_dir = ROOT / "notebooks", DOCS / "examples" / "notebooks"
    dst_dir.mkdir(parents=True, exist_ok=True)
    sources = {p.name: p for p in sorted(src_dir.glob("*.py"))} if src_dir.is_dir() else {}
    for name, src in sources.items():
        dst = dst_dir / name
        if not dst.exists() or dst.read_bytes() != src.read_bytes():
            shutil.copyfile(src, dst)
    for stale in dst_dir.glob("*.py"):
        if stale.name not in sources:
            stale.unlink()


# -- the API reference: vbictl.__all__ grouped by layer -----------------------
# (layer title, module prefixes, one-line description), in DESIGN.md's data-flow order.
LAYERS = [
    ("Units", ("vbictl.units",),
     "SI values of US customary units and IRI conversions (:mod:`vbictl.units`). "
     "Multiply a US number by a unit to get SI; divide an SI result by it to read it back."),
    ("Models", ("vbictl.bridges", "vbictl.vehicles", "vbictl.examples"),
     "Bridges and vehicles: physical parameters, validation, derived quantities; each "
     "model is a ``control.StateSpace`` itself. :mod:`vbictl.examples` holds the study "
     "notes' parameter sets."),
    ("Coupling", ("vbictl.coupling",),
     "The time-varying vehicle-bridge coupling as a python-control system."),
    ("Profiles", ("vbictl.profiles",),
     "The :class:`~vbictl.Profile` type, file formats, roughness indices, ISO 8608, "
     "spectra, band filters, straightedge checks and grinding."),
    ("Reference data", ("vbictl.datasets",),
     "The study notes' public reference profiles (:mod:`vbictl.datasets`): pinned URLs and "
     "SHA-256 hashes, local copies and a user cache first, a download otherwise."),
    ("Simulation", ("vbictl.simulate",),
     "Crossings: the fast batched engine, the python-control reference path and the "
     "results."),
    ("Frequency analysis", ("vbictl.frequency", "vbictl.metrics"),
     "Wavelength and forcing frequency, spatial-frequency responses, PSD propagation, "
     "frozen systems, DAF-speed maps."),
    ("Studies and events", ("vbictl.studies", "vbictl.events"),
     "Parameter sweeps and Monte Carlo to ``xarray.Dataset``; the decoupled and multi-event "
     "methods (event sequences, platoons, random traffic)."),
    ("Remedies", ("vbictl.remedies",),
     "Bridge-aware grinding: the least machine-cuttable grinding that keeps every vehicle's "
     "DAF under a target, as a linear program on the crossings' exact response."),
    ("Assessment", ("vbictl.assessment", "vbictl.assess"),
     "The main job, ``vbictl assess``, as a library call: a measured profile and a bridge "
     "in, roughness, spectra, DAF and IM per vehicle and speed, and remedies out."),
    ("Plotting", ("vbictl.plotting",),
     "Figures for every result type (:mod:`vbictl.plotting`, the only layer that imports "
     "matplotlib)."),
    ("Command line", ("vbictl.cli",),
     "The ``vbictl`` command (:mod:`vbictl.cli`); each sub-command only wires library calls."),
]
# Sub-headings inside the profiles layer, by defining module.
PROFILE_TOPICS = {
    "vbictl.profiles.profile": "The profile type",
    "vbictl.profiles.io": "Profile files",
    "vbictl.profiles.roughness": "Roughness indices (IRI, MRI, HRI)",
    "vbictl.profiles.spectral": "Spectra",
    "vbictl.profiles.iso8608": "ISO 8608 roads",
    "vbictl.profiles.filters": "Band filters",
    "vbictl.profiles.straightedge": "Straightedge checks",
    "vbictl.profiles.grinding": "Grinding a machine can cut",
}


def _defining_module(name: str, obj, namespace) -> str:
    """Module that defines ``obj``: ``__module__`` for functions and classes; for data
    (floats, tuples), the deepest ``vbictl`` module that exports it in its ``__all__``."""
    if inspect.ismodule(obj):
        return obj.__name__
    mod = getattr(obj, "__module__", None)
    if isinstance(mod, str) and mod.startswith("vbictl") and (
            inspect.isclass(obj) or inspect.isroutine(obj)):
        return mod
    hits = [m_name for m_name, m in sorted(sys.modules.items())
            if m_name.startswith("vbictl") and name in getattr(m, "__all__", ())
            and getattr(m, name, None) is obj]
    return max(hits, key=lambda m: m.count("."), default=namespace)


def _layer_of(module: str) -> str:
    for title, prefixes, _ in LAYERS:
        if any(module == p or module.startswith(p + ".") for p in prefixes):
            return title
    return "Other"


def _rst_table(rows: list[tuple[str, ...]], header: tuple[str, ...]) -> list[str]:
    out = [".. list-table::", "   :header-rows: 1", ""]
    for row in [header] + rows:
        out += [f"   * - {row[0]}"] + [f"     - {cell}" for cell in row[1:]]
    return out + [""]


def _autosummary(module: str, names: list[str]) -> list[str]:
    if not names:
        return []
    return ([f".. currentmodule:: {module}", "", ".. autosummary::", "   :toctree: api/generated",
             "   :nosignatures:", ""] + [f"   {n}" for n in names] + [""])


def _data_rows(module: str, names: list[str]) -> list[tuple[str, ...]]:
    """(name, value, ``#:`` comment of the defining module) of public constants."""
    from sphinx.pycode import ModuleAnalyzer

    mod = importlib.import_module(module)
    rows = []
    for n in names:
        value = getattr(mod, n)
        text = f"{value:.10g}" if isinstance(value, float) else repr(value)
        if len(text) > 40:
            text = (f"{type(value).__name__} of {len(value)}" if hasattr(value, "__len__")
                    else text[:37] + "...")
        try:
            source = _defining_module(n, value, module)
            comment = ModuleAnalyzer.for_module(source).find_attr_docs().get(("", n), [])
        except Exception:  # a constant without source: no description
            comment = []
        rows.append((f"``{module}.{n}``", f"``{text}``", " ".join(comment).strip() or "--"))
    return rows


def _cli_help() -> list[str]:
    """``vbictl --help`` and each sub-command's ``--help``, as literal blocks."""
    from vbictl import cli

    os.environ["COLUMNS"] = "92"  # argparse wraps to the terminal width
    parser = cli.build_parser()
    out = ["``vbictl --help``::", ""]
    out += ["   " + line for line in parser.format_help().splitlines()] + [""]
    subactions = [a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction"]
    for action in subactions:
        for cmd, sub in action.choices.items():
            out += [f"``vbictl {cmd} --help``::", ""]
            out += ["   " + line for line in sub.format_help().splitlines()] + [""]
    return out


def _api_sections() -> tuple[str, set[str]]:
    """The rst of the API reference's body (see ``api.md``) and the full names of
    its autosummary entries (the stub pages autosummary will write)."""
    groups: dict[str, dict[str, list]] = {t: {} for t, _, _ in LAYERS}
    groups["Other"] = {}
    from vbictl import plotting

    top = [(n, getattr(vbictl, n)) for n in vbictl.__all__]
    # Each object once, under its shortest public name: ``vbictl.X`` beats
    # ``vbictl.studies.X`` when a module in __all__ also re-exports X at the top.
    seen = {n for n, o in top if not inspect.ismodule(o)}
    entries = []
    for name, obj in top:
        if not inspect.ismodule(obj):
            entries.append((name, obj, "vbictl"))
            continue
        # A module in vbictl.__all__ (units, examples...): its own public names.
        entries += [(sub, getattr(obj, sub), obj.__name__) for sub in getattr(obj, "__all__", [])
                    if not (sub in seen and getattr(vbictl, sub, None) is getattr(obj, sub))]
    entries += [(n, getattr(plotting, n), "vbictl.plotting") for n in plotting.__all__]
    for name, obj, namespace in entries:
        module = _defining_module(name, obj, namespace)
        kind = "api" if (inspect.isclass(obj) or callable(obj)) else "data"
        groups[_layer_of(module)].setdefault(module, []).append((kind, namespace, name))

    lines: list[str] = []
    stubs = {"vbictl.cli.main"} | {f"{ns}.{name}" for module in groups.values()
                                   for items in module.values()
                                   for kind, ns, name in items if kind == "api"}
    for title, prefixes, blurb in LAYERS + [("Other", (), "Public names not yet filed under a "
                                                        "layer.")]:
        modules = groups[title]
        if not modules and title != "Command line":
            continue
        lines += [title, "-" * len(title), "", blurb, ""]
        # Targets for :mod:`vbictl.units` and friends (the objects themselves are
        # documented under their public names, mostly vbictl.X).
        for mod in prefixes:
            short = mod.rsplit(".", 1)[-1]
            obj = getattr(vbictl, short, None)
            shadowed = obj is not None and not inspect.ismodule(obj)  # vbictl.assess()
            if importlib.util.find_spec(mod) is not None and not shadowed:
                lines += [f".. py:module:: {mod}", ""]
        for module, items in modules.items():
            if title == "Profiles":
                topic = PROFILE_TOPICS.get(module, f"``{module}``")
                lines += [topic, "~" * len(topic), ""]
            by_ns: dict[str, list[str]] = {}
            data: dict[str, list[str]] = {}
            for kind, ns, name in items:
                (by_ns if kind == "api" else data).setdefault(ns, []).append(name)
            for ns, names in by_ns.items():
                lines += _autosummary(ns, names)
            for ns, names in data.items():
                lines += _rst_table(_data_rows(ns, names), ("constant", "value (SI)", "meaning"))
        if title == "Command line":
            lines += _autosummary("vbictl.cli", ["main"]) + _cli_help()
    return "\n".join(lines) + "\n", stubs


def _write_if_changed(path: Path, text: str) -> None:
    if not path.exists() or path.read_text() != text:
        path.write_text(text)


_sync_notebooks()
_sections, _stubs = _api_sections()
_write_if_changed(DOCS / "_api_sections.rst", _sections)
# autosummary never deletes a stub: drop those of names no longer public, which
# would otherwise warn "document isn't included in any toctree".
for _stale in (DOCS / "api" / "generated").glob("*.rst"):
    if _stale.stem not in _stubs:
        _stale.unlink()
