"""The public namespace: one import path, every name resolvable, loaded on first use.

``import vbictl`` and ``vbictl --help`` must not pay for python-control, scipy, xarray or
matplotlib (before the lazy loading ``vbictl --help`` took 5 s, ``import vbictl`` 3.5-5 s,
most of it in libraries the call did not use).
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

import vbictl as vb

HEAVY = ("control", "scipy", "xarray", "matplotlib", "pandas", "numba", "pooch")


def _loaded_after(code: str) -> set:
    """The heavy libraries in ``sys.modules`` after running ``code`` in a fresh interpreter."""
    probe = f"{code}\nimport json, sys\nprint(json.dumps(sorted(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         check=True).stdout.strip().splitlines()[-1]
    return {m for m in json.loads(out) if m.split(".")[0] in HEAVY}


def test_import_vbictl_loads_no_heavy_library():
    assert _loaded_after("import vbictl") == set()


def test_the_command_line_parser_loads_no_heavy_library():
    assert _loaded_after("from vbictl.cli import build_parser; build_parser()") == set()


def test_every_public_name_resolves_to_its_defining_module():
    for name in vb.__all__:
        value = getattr(vb, name)
        assert value is not None, name
    assert set(dir(vb)) >= set(vb.__all__)
    with pytest.raises(AttributeError, match="no attribute 'nonsense'"):
        vb.nonsense  # noqa: B018


def test_profiles_and_frequency_export_all_their_names():
    # the lazy table spells out these two modules' __all__: it must not drift from them
    assert set(vb._PUBLIC["vbictl.profiles"]) == set(vb.profiles.__all__)
    assert set(vb._PUBLIC["vbictl.frequency"]) == set(vb.frequency.__all__)
    for module, names in vb._PUBLIC.items():
        mod = __import__(module, fromlist=["_"])
        exported = getattr(mod, "__all__", names)
        assert set(names) <= set(exported), module


def test_command_line_choices_agree_with_the_library():
    from vbictl.assessment import builtin_vehicles
    from vbictl.cli import _common
    from vbictl.metrics import DAF_SENSES, DAF_WINDOWS
    from vbictl.profiles.grinding import GRIND_METHODS
    from vbictl.profiles.roughness import IRI_INIT_OPTIONS
    from vbictl.profiles.straightedge import KINDS

    assert _common.STRAIGHTEDGE_KINDS == KINDS
    assert _common.GRIND_METHODS == GRIND_METHODS
    assert _common.IRI_INIT_OPTIONS == IRI_INIT_OPTIONS
    assert list(_common.BUILTIN_VEHICLES) == list(builtin_vehicles())
    assert list(_common.DAF_WINDOWS) == list(DAF_WINDOWS)
    assert _common.DAF_SENSES == DAF_SENSES


def test_star_import_gives_the_whole_namespace():
    scope: dict = {}
    exec("from vbictl import *", scope)  # noqa: S102
    assert set(vb.__all__) <= set(scope)
    assert json.dumps(sorted(vb.__all__))  # names, not objects


def _public_signatures():
    """``(qualified name, signature)`` of every public function in ``vbictl.__all__`` and of
    the public methods (``__init__`` included) its classes define themselves."""
    import inspect

    for name in vb.__all__:
        obj = getattr(vb, name)
        if inspect.isfunction(obj):
            yield name, inspect.signature(obj)
        elif inspect.isclass(obj) and obj.__module__.startswith("vbictl"):
            for attr, member in vars(obj).items():
                if attr.startswith("_") and attr != "__init__":
                    continue
                if isinstance(member, (classmethod, staticmethod)):
                    member = member.__func__
                if inspect.isfunction(member):
                    yield f"{name}.{attr}", inspect.signature(member)


def test_every_public_parameter_is_annotated():
    # Exceptions, by kind: ``self``/``cls``, and ``*args``/``**kwargs``, which pass their
    # values through unread (to python-control, matplotlib or the crossing a study runs).
    import inspect

    passed_through = (inspect.Parameter.VAR_POSITIONAL, inspect.Parameter.VAR_KEYWORD)
    total, missing = 0, []
    for name, sig in _public_signatures():
        for p in sig.parameters.values():
            if p.name in ("self", "cls") or p.kind in passed_through:
                continue
            total += 1
            if p.annotation is inspect.Parameter.empty:
                missing.append(f"{name}({p.name})")
    assert total > 500  # the walk found the API
    assert not missing, (f"{len(missing)} of {total} public parameters have no annotation: "
                         + ", ".join(missing))
