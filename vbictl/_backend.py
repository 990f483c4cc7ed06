"""Which compute backend runs: numba when it is installed, numpy otherwise.

Private. Shared by the crossing engine (:mod:`vbictl._engine`) and the IRI
filter (:mod:`vbictl.profiles.roughness`), whose public functions take
``backend="auto" | "numpy" | "numba"``.
"""

from __future__ import annotations

#: The accepted values of a ``backend`` keyword.
BACKENDS = ("auto", "numpy", "numba")

_NUMBA = None


def numba_available() -> bool:
    """Whether the numba kernels can be used (numba importable)."""
    global _NUMBA
    if _NUMBA is None:
        try:
            import numba  # noqa: F401
        except ImportError:
            _NUMBA = False
        else:
            _NUMBA = True
    return _NUMBA


def resolve_backend(backend: str) -> str:
    """``"numpy"`` or ``"numba"`` for a ``backend`` keyword; a clear error otherwise."""
    if backend not in BACKENDS:
        raise ValueError(f"backend must be one of {', '.join(map(repr, BACKENDS))}; "
                         f"got {backend!r}")
    if backend == "auto":
        return "numba" if numba_available() else "numpy"
    if backend == "numba" and not numba_available():
        raise ImportError("backend='numba' needs numba: pip install 'vbictl[fast]' "
                          "(or backend='auto' to fall back to numpy)")
    return backend
