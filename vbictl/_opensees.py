"""Reading a live OpenSeesPy model's modes for :meth:`vbictl.ModalBridge.from_opensees`.

Private, in the models layer; OpenSeesPy is the optional extra ``vbictl[fe]`` and is
imported only here, when called. On Debian its wheel needs the system BLAS and LAPACK
(``apt-get install libblas3 liblapack3``).

The modal masses are checked rather than assumed. OpenSees' eigensolvers return
mass-normalised vectors, but a model may be solved otherwise (``-fullGenLapack``, a user's
own scaling) and OpenSees does not expose ``M``. It does expose ``K phi``: displace the
model into the mode (``setNodeDisp``) and the nodal resisting forces (``reactions``) are
``K phi``. With ``K phi = lambda M phi``, ``M_j = phi_j^T K phi_j / lambda_j`` exactly --
one pass over the nodes per mode, where assembling ``M`` (``GimmeMCK`` and ``printA``)
would cost a dense factorisation. Where OpenSees can say (``ops.modalProperties``: each
mode's participating mass and factor in a rigid direction, which use the mass matrix) the
two are compared, so a mode that is not one of the model's ``K`` and ``M`` is refused.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from . import _validation as check

_AXES = {"x": 0, "y": 1, "z": 2}
#: Load pattern and time series tags of the static solves (removed afterwards).
_TAG = 917_314


def opensees():
    """The ``openseespy.opensees`` module, or an ImportError that says how to get it."""
    try:
        import openseespy.opensees as ops
    except Exception as exc:  # ImportError, or the OSError of a missing BLAS/LAPACK
        raise ImportError(
            "ModalBridge.from_opensees needs OpenSeesPy: pip install 'vbictl[fe]' (on Debian "
            f"also apt-get install libblas3 liblapack3); importing it failed: {exc}") from exc
    return ops


def _group(name, value, nodes) -> tuple[int, ...]:
    """A station or response point: one node tag, or a tuple of them (their mean)."""
    tags = tuple(value) if isinstance(value, (tuple, list)) else (value,)
    if not tags:
        raise ValueError(f"{name} is an empty group of nodes")
    for t in tags:
        if isinstance(t, bool) or not isinstance(t, (int, np.integer)):
            raise TypeError(f"{name} must be a node tag (int) or a tuple of them, got {value!r}")
        if int(t) not in nodes:
            raise ValueError(f"{name}: node {t} is not in the OpenSees model")
    return tuple(int(t) for t in tags)


def _paths(path_nodes, nodes) -> tuple[list[str], list[list[tuple[int, ...]]]]:
    if isinstance(path_nodes, Mapping):
        named = list(path_nodes.items())
    elif isinstance(path_nodes, (list, tuple, np.ndarray)):
        named = [("path 0", path_nodes)]
    else:
        raise TypeError("path_nodes must be a sequence of node tags (one path) or a mapping "
                        f"of path names to such sequences, got {type(path_nodes).__name__}")
    if not named:
        raise ValueError("path_nodes names no path")
    names, groups = [], []
    for pname, seq in named:
        seq = list(seq)
        if len(seq) < 2:
            raise ValueError(f"path {pname!r} needs at least 2 stations, got {len(seq)}")
        names.append(str(pname))
        groups.append([_group(f"path {pname!r}, station {k}", v, nodes)
                       for k, v in enumerate(seq)])
    return names, groups


def _vertical(vertical, ndm) -> tuple[int, float]:
    if vertical is None:
        vertical = "y" if ndm == 2 else "z"
    if not isinstance(vertical, str) or vertical.lstrip("-") not in _AXES:
        raise ValueError(f"vertical must be one of 'x', 'y', 'z', '-x', '-y', '-z', got "
                         f"{vertical!r}")
    axis = _AXES[vertical.lstrip("-")]
    if axis >= ndm:
        raise ValueError(f"vertical={vertical!r} is not an axis of this {ndm}-D model")
    return axis, (-1.0 if vertical.startswith("-") else 1.0)


class _Reader:
    """Vertical deflection and slope along the path of nodal vectors (mode or static)."""

    def __init__(self, ops, ndm, axis, sign, use_rotations):
        self.ops, self.ndm, self.axis, self.sign = ops, ndm, axis, sign
        self.e = np.zeros(3)
        self.e[axis] = sign
        self.use_rotations = use_rotations

    def rotation(self, vec) -> np.ndarray | None:
        """The rotation vector (3,) of a nodal vector, or None (no rotational DOFs)."""
        if self.ndm == 2:
            return np.array([0.0, 0.0, vec[2]]) if len(vec) >= 3 else None
        return np.asarray(vec[3:6], float) if len(vec) >= 6 else None

    def deflection(self, vec) -> float:
        return self.sign * vec[self.axis]

    def slope(self, vec, tangent) -> float | None:
        # a small rotation theta moves a point at distance ds along t by theta x t ds, so
        # the rise along the path is ((theta x t) . e_up) ds
        th = self.rotation(vec)
        if th is None or not self.use_rotations:
            return None
        return float(np.dot(np.cross(th, tangent), self.e))


def _coords(ops, tags) -> np.ndarray:
    """Centroid of nodes, padded to 3-D."""
    c = np.mean([ops.nodeCoord(t) for t in tags], axis=0)
    return np.concatenate([c, np.zeros(3 - c.size)])


def _stations(ops, groups, length_unit):
    c = np.array([_coords(ops, g) for g in groups]) * length_unit
    seg = np.linalg.norm(np.diff(c, axis=0), axis=1)
    if np.any(seg <= 0):
        k = int(np.argmax(seg <= 0))
        raise ValueError(f"path stations {k} and {k + 1} are at the same place")
    s = np.concatenate([[0.0], np.cumsum(seg)])
    # tangents: central differences of the centroids, one-sided at the ends
    d = np.gradient(c, s, axis=0)
    t = d / np.linalg.norm(d, axis=1)[:, None]
    return s, c, t


def _project(point, c, s) -> float:
    """Station of the point of the polyline ``c`` (at stations ``s``) nearest ``point``."""
    best, station = np.inf, 0.0
    for k in range(len(s) - 1):
        d = c[k + 1] - c[k]
        u = float(np.clip(np.dot(point - c[k], d) / np.dot(d, d), 0.0, 1.0))
        dist = np.linalg.norm(point - (c[k] + u * d))
        if dist < best:
            best, station = dist, s[k] + u * (s[k + 1] - s[k])
    return float(station)


def _modal_masses(ops, lam, nodes) -> np.ndarray:
    """``phi_j^T K phi_j / lambda_j`` in model units (module docstring)."""
    ndf = {t: ops.getNDF(t)[0] for t in nodes}

    def place(vectors):
        for t in nodes:
            for d in range(ndf[t]):
                ops.setNodeDisp(t, d + 1, vectors[t][d], "-commit")

    def forces():
        ops.reactions()
        return {t: np.asarray(ops.nodeReaction(t), float) for t in nodes}

    zero = {t: np.zeros(ndf[t]) for t in nodes}
    place(zero)
    base = forces()  # minus any applied nodal loads: what a displaced state adds is K phi
    masses = np.empty(lam.size)
    try:
        for j in range(lam.size):
            phi = {t: np.asarray(ops.nodeEigenvector(t, j + 1), float) for t in nodes}
            place(phi)
            f = forces()
            masses[j] = sum(float(np.dot(phi[t], f[t] - base[t])) for t in nodes) / lam[j]
    finally:
        place(zero)
    return masses


def _mass_matrix_masses(ops, n_modes) -> np.ndarray:
    """``phi_j^T M phi_j`` from OpenSees' own mass matrix, where it can be had: the
    participation of each mode in its most excited direction (``ops.modalProperties``:
    participating mass ``(phi^T M r)^2 / (phi^T M phi)`` over the factor
    ``phi^T M r / (phi^T M phi)`` squared). NaN for a mode that no rigid direction excites
    (antisymmetric modes), or all NaN on an OpenSees without ``modalProperties``."""
    out = np.full(n_modes, np.nan)
    try:
        props = ops.modalProperties("-return")
    except Exception:  # older OpenSees, or a model it cannot analyse: K alone
        return out
    total = max(list(props.get("totalMass", [])) + [0.0])
    best = np.zeros(n_modes)  # each mode's largest participating mass so far
    for key in props:
        direction = key[len("partiFactor"):]
        if not key.startswith("partiFactor") or "partiMass" + direction not in props:
            continue
        gamma = np.asarray(props[key], float)[:n_modes]
        mass = np.asarray(props["partiMass" + direction], float)[:n_modes]
        if gamma.size != n_modes or mass.size != n_modes:
            continue
        # the most excited direction, where it carries a clear share of the model's mass
        use = (mass > best) & (mass > 1e-6 * total) & (gamma != 0)
        out[use] = mass[use] / gamma[use] ** 2
        best = np.maximum(best, mass)
    return out


#: A mode whose vertical motion on the paths and response points is below this fraction
#: of its eigenvector's largest translation is one no wheel load excites (round-off is
#: ~1e-16; a mode the paths see weakly, a torsional one near the axis, is far above it).
UNSEEN = 1e-6


def _refuse_unseen_modes(ops, nodes, ndm, lam, shapes, r_shapes) -> None:
    """ValueError for a mode with no vertical motion where the bridge looks (an axial,
    in-plane or lateral mode): kept, its round-off vertical shape would be rescaled to
    peak 1 (by ~1e17) and take one of ``n_modes`` from the bending modes, silently."""
    seen = np.max(np.abs(shapes), axis=(0, 1))
    for values in r_shapes.values():
        seen = np.maximum(seen, np.abs(values))
    for j in range(lam.size):
        peak = max(float(np.max(np.abs(np.asarray(ops.nodeEigenvector(t, j + 1),
                                                  float)[:ndm]))) for t in nodes)
        if seen[j] < UNSEEN * peak:
            f = np.sqrt(lam[j]) / (2 * np.pi)
            raise ValueError(
                f"mode {j + 1} ({f:.6g} Hz) has no vertical motion "
                f"on the paths or at the response points: {seen[j]:.2g} against its "
                f"eigenvector's largest translation {peak:.2g} (below {UNSEEN:g} of it). No "
                "vertical wheel load excites it -- an axial, in-plane or lateral mode, or one "
                "the paths do not see -- and it would take one of the n_modes. Restrain the "
                "degrees of freedom it moves (ops.fix: a beam's axial displacement, a deck's "
                "in-plane ones), or add a path or response point where it moves vertically")


def _static_analysis(ops):
    ops.wipeAnalysis()
    ops.constraints("Transformation")
    ops.numberer("RCM")
    ops.system("BandGeneral")
    ops.algorithm("Linear")
    ops.integrator("LoadControl", 1.0)
    ops.analysis("Static")


def read_modes(path_nodes, response_nodes, n_modes, *, vertical, length_unit, force_unit,
               static, use_rotations, solver) -> dict:
    """The keyword arguments of :class:`vbictl.ModalBridge` from the model in memory."""
    ops = opensees()
    n_modes = check.positive_int("n_modes", n_modes)
    length_unit = check.positive("length_unit", length_unit)
    force_unit = check.positive("force_unit", force_unit)
    nodes = list(ops.getNodeTags())
    if not nodes:
        raise ValueError("the OpenSees model has no nodes: build it before from_opensees")
    node_set = set(nodes)
    names, groups = _paths(path_nodes, node_set)
    if response_nodes is None:
        response_nodes = {}
    if not isinstance(response_nodes, Mapping):
        raise TypeError("response_nodes must be a mapping of names to node tags (or tuples), "
                        f"got {type(response_nodes).__name__}")
    responses = {str(k): _group(f"response_nodes[{k!r}]", v, node_set)
                 for k, v in response_nodes.items()}
    ndm = int(ops.getNDM()[0])
    axis, sign = _vertical(vertical, ndm)
    if static and ops.getPatterns():
        raise ValueError("from_opensees(static=True) solves the model under its own unit "
                         f"loads: remove the model's load patterns {list(ops.getPatterns())} "
                         "first, or pass static=False")
    geometry = [_stations(ops, g, length_unit) for g in groups]
    s0 = geometry[0][0]
    for pname, (s, _, _) in zip(names[1:], geometry[1:]):
        if s.shape != s0.shape or np.max(np.abs(s - s0)) > 1e-6 * s0[-1]:
            raise ValueError(f"path {pname!r} has other stations than path {names[0]!r}: "
                             "every path of a ModalBridge shares the stations (give the "
                             "paths equally spaced nodes)")
    read = _Reader(ops, ndm, axis, sign, use_rotations)

    def along(vector_of):
        """Deflections and slopes (n_paths, n_stations) of nodal vectors ``vector_of(t)``."""
        w = np.empty((len(groups), s0.size))
        th = np.empty_like(w)
        for p, (g, (_, _, tang)) in enumerate(zip(groups, geometry)):
            for k, tags in enumerate(g):
                vecs = [vector_of(t) for t in tags]
                w[p, k] = np.mean([read.deflection(v) for v in vecs])
                sl = [read.slope(v, tang[k]) for v in vecs]
                th[p, k] = np.nan if any(x is None for x in sl) else np.mean(sl)
        return w, th

    _static_analysis(ops)  # Transformation: rigid links and equalDOF are fine
    try:
        lam = np.asarray(ops.eigen(solver, n_modes), float)
    except Exception as exc:  # OpenSeesError; the solver's reason is on stderr
        raise RuntimeError(
            f"ops.eigen({solver!r}, {n_modes}) failed ({exc}): give the model mass at its "
            "free degrees of freedom (elements' -mass, or ops.mass), restrain it against "
            "rigid-body motion, and keep n_modes below its number of free DOFs with "
            "mass") from exc
    if lam.size < n_modes:
        raise RuntimeError(f"ops.eigen returned {lam.size} of {n_modes} modes")
    if np.any(lam <= 0):
        j = int(np.argmax(lam <= 0))
        raise ValueError(f"mode {j + 1} has eigenvalue {lam[j]:g} <= 0: the model is a "
                         "mechanism (restrain it) or n_modes reaches spurious modes")
    shapes = np.empty((len(groups), s0.size, n_modes))
    slopes = np.empty_like(shapes)
    r_shapes = {key: np.empty(n_modes) for key in responses}
    for j in range(n_modes):
        w, th = along(lambda t, j=j: ops.nodeEigenvector(t, j + 1))
        shapes[..., j], slopes[..., j] = w, th
        for key, tags in responses.items():
            r_shapes[key][j] = np.mean([read.deflection(ops.nodeEigenvector(t, j + 1))
                                        for t in tags])
    _refuse_unseen_modes(ops, nodes, ndm, lam, shapes, r_shapes)
    from_m = _mass_matrix_masses(ops, n_modes)
    masses = _modal_masses(ops, lam, nodes)
    known = np.isfinite(from_m)
    off = np.abs(from_m[known] / masses[known] - 1) if known.any() else np.zeros(0)
    if off.size and np.max(off) > 1e-6:
        j = int(np.flatnonzero(known)[np.argmax(off)])
        raise ValueError(
            f"mode {j + 1}: phi^T K phi / lambda = {masses[j]:.6g} but phi^T M phi = "
            f"{from_m[j]:.6g} from the model's masses (ops.modalProperties), relative "
            f"difference {np.max(off):.1e} > 1e-6: the eigenvectors are not modes of this "
            "model's K and M (was the model changed after its eigen analysis?)")
    if not np.all(np.isfinite(masses) & (masses > 0)):
        j = int(np.argmax(~(np.isfinite(masses) & (masses > 0))))
        raise ValueError(f"mode {j + 1}: its modal mass phi^T K phi / lambda = {masses[j]:g} "
                         "is not positive, so the eigenvector is not a mode of this model's "
                         "K and M (a model changed after ops.eigen, or elements whose "
                         "resisting forces OpenSees does not report)")
    ops.wipeAnalysis()
    c0 = geometry[0][1]
    r_stations = {key: _project(_coords(ops, tags) * length_unit, c0, s0)
                  for key, tags in responses.items()}
    influence = {}
    if static and responses:
        ops.timeSeries("Constant", _TAG)
        try:
            for key, tags in responses.items():
                ops.pattern("Plain", _TAG, _TAG)
                for t in tags:  # a unit downward load, split over the point's nodes
                    load = np.zeros(ops.getNDF(t)[0])
                    load[axis] = -sign / len(tags)
                    ops.load(t, *load)
                _static_analysis(ops)
                if ops.analyze(1) != 0:
                    raise RuntimeError(f"OpenSees' static solve under a unit load at {key!r} "
                                       "failed")
                # Maxwell-Betti: the deflection along the path under a unit load at the
                # point is the point's deflection under a unit load moving along the path
                w, _ = along(lambda t: ops.nodeDisp(t))
                influence[key] = -w * length_unit / force_unit  # downward per unit downward
                ops.remove("loadPattern", _TAG)
                ops.wipeAnalysis()
                ops.reset()
        finally:
            ops.remove("timeSeries", _TAG)
            ops.wipeAnalysis()
            ops.reset()
    have_slopes = not np.isnan(slopes).any()
    return {
        "frequencies": np.sqrt(lam) / (2 * np.pi),
        "stations": s0,
        "shapes": shapes,
        # rotations are d(deflection)/ds in the model's length unit
        "slopes": slopes / length_unit if have_slopes else None,
        # the model's mass unit: force_unit s^2 / length_unit
        "modal_mass": masses * force_unit / length_unit,
        "response_points": r_shapes or None,
        "response_stations": r_stations or None,
        "static_influence": influence or None,
        "paths": names,
    }
