"""The base of vbictl's linear time-invariant models: a ``control.StateSpace`` whose
matrices come from physical parameters, immutable once made.

What python-control 0.10 does with a system decides the shape of this class (read from its
``statesp.py``, ``iosys.py``, ``nlsys.py``):

* It never constructs ``type(self)(...)`` or ``self.__class__(...)``: arithmetic,
  ``feedback``, ``series``, indexing (``sys[out, in]``), ``sample``, ``minreal`` and
  ``interconnect`` all build plain ``StateSpace`` objects. So a model may have a physical
  constructor, and what python-control derives from it is an ordinary system.
* It copies with ``copy.deepcopy`` (``InputOutputSystem.copy``, which ``interconnect``
  calls for subsystems whose names clash), and its systems hold lambdas, so they do not
  pickle. A model deep-copies by sharing its read-only arrays, and pickles (and
  ``copy.copy``-s) as its constructor arguments (dask ships models to workers that way),
  plus whatever a user changed on python-control's side since (signal names, ``dt``...).
* ``StateSpace.__init__`` costs about 0.1 ms -- as much as one batched crossing -- so the
  python-control part is built on first use: the crossing engine and the sweeps read only
  the physical parameters and never pay for it. Every attribute python-control's
  ``StateSpace.__init__`` sets (``A``... ``name``, ``input_index``, ``updfcn``...; read off
  a probe system, so for the installed version) gets a non-data descriptor here that builds
  the system when first read; once built, the instance's own values win and are read at
  full speed. (A ``__getattr__`` would do it too, but would slow every attribute access.)
  The build holds a lock, so a model first read from several threads at once is built
  once and every thread reads the built system, never the class defaults.
"""

from __future__ import annotations

import copy
import inspect
import threading

import control as ct
import numpy as np

__all__ = ["LTIModel", "indexed"]

_MATRICES = ("A", "B", "C", "D")
_ALSO_LOCKED = frozenset(_MATRICES + ("_locked",))
# python-control's update and output functions: each build makes its own (closures over
# their system, which do not pickle), so a copy never takes them from the original
_REMADE = frozenset({"updfcn", "outfcn"})

# Held while a model's python-control part is built. One lock for every model (builds take
# ~0.1 ms, so serialising them costs nothing) keeps the lock off the instances, which
# deep-copy and pickle; re-entrant, as a build may build another model it reads.
_BUILD_LOCK = threading.RLock()


def indexed(name: str, count: int) -> list[str]:
    """Signal names ``name`` (one) or ``name[0]``, ``name[1]``... (several)."""
    return [name] if count == 1 else [f"{name}[{i}]" for i in range(count)]


def _rebuild(cls, arguments):
    # module level, so that pickle can name it
    return cls(**arguments)


def _same(a, b) -> bool:
    """Whether ``a`` and ``b`` are equal values of the same type."""
    # the type too: python-control's dt=True (discrete, unspecified step) == 1 (a 1 s step)
    try:
        return type(a) is type(b) and bool(a == b)
    except (TypeError, ValueError):  # e.g. arrays in a dict: taken as changed, so carried over
        return False


def _building_here(d) -> bool:
    """Whether this thread is building the model whose ``__dict__`` is ``d``."""
    return d.get("_building") == threading.get_ident()


class _BuiltOnRead:
    """A python-control attribute of a model: reading it builds the system first.

    A non-data descriptor: once the system is built the value sits in the instance's
    ``__dict__``, which then wins, so python-control's simulations read it at full speed.
    """

    def __init__(self, name: str):
        self.name = name

    def __get__(self, obj, objtype=None):
        if obj is not None and obj._build_system():
            try:
                return obj.__dict__[self.name]
            except KeyError:
                raise AttributeError(self.name) from None
        # the class, or python-control's own __init__ reading it before it sets it (its
        # class default, or AttributeError as for a plain system)
        return getattr(super(LTIModel, objtype or type(obj)), self.name)


def _python_control_attributes() -> tuple[str, ...]:
    """What ``StateSpace.__init__`` sets on a system (named: no generic name is used up)."""
    return tuple(vars(ct.ss([[0.0]], [[0.0]], [[0.0]], [[0.0]], name="vbictl-probe")))


class LTIModel(ct.StateSpace):
    """A ``control.StateSpace`` made from physical parameters (private base).

    A subclass sets its parameters in ``__init__``, ends it with :meth:`_finish`, and
    implements :meth:`_system` (matrices and signal names from the parameters). After
    ``_finish`` every attribute ``__init__`` set, and ``A``, ``B``, ``C``, ``D``, is
    read-only (arrays too); the system name and signal names stay python-control's.
    """

    #: Constructor parameters stored under another attribute name.
    _ARGUMENT_ATTRIBUTES = {"name": "_given_name"}

    # -- construction ---------------------------------------------------------------------
    def _finish(self, name) -> None:
        """End of a subclass's ``__init__``: freeze what it set; the system comes later."""
        if name is not None and not isinstance(name, str):
            raise TypeError(f"name must be a string or None, got {type(name).__name__}")
        d = self.__dict__
        for key, value in d.items():
            if type(value) is np.ndarray:
                # a copy: a caller's own array must not turn read-only, nor change the model
                value = value.copy()
                value.flags.writeable = False
                d[key] = value
        d["_given_name"] = name
        d["_locked"] = frozenset(d.keys() | _ALSO_LOCKED)

    def _system(self):  # pragma: no cover - abstract
        """``(A, B, C, D, {"inputs": ..., "outputs": ..., "states": ...})``."""
        raise NotImplementedError

    def _build_system(self) -> bool:
        """Build the python-control part once; True once built.

        False before ``_finish``, and to the building thread itself (python-control's
        ``__init__`` reading an attribute before it sets it). Another thread waits for the
        build to end.
        """
        d = self.__dict__
        if d.get("_built"):  # the fast path: no lock once built
            return True
        if "_locked" not in d:
            return False
        with _BUILD_LOCK:
            if d.get("_built"):  # built by another thread while this one waited
                return True
            if "_building" in d:  # under the lock, only this thread can be building
                return False
            d["_building"] = threading.get_ident()
            try:
                A, B, C, D, labels = self._system()
                ct.StateSpace.__init__(self, A, B, C, D, name=d["_given_name"], **labels)
            finally:
                del d["_building"]
            d["_built"] = True
        return True

    # -- immutability ---------------------------------------------------------------------
    def _check_settable(self, name: str) -> None:
        d = self.__dict__
        if name in d.get("_locked", ()) and not _building_here(d):
            raise AttributeError(
                f"{type(self).__name__}.{name} is read-only: a vbictl model is immutable; "
                f"make a changed one with .replace(...)")

    def __setattr__(self, name, value):
        d = self.__dict__
        if "_locked" not in d:
            pass  # the subclass's __init__
        elif _building_here(d):
            if name in _MATRICES:
                # read-only before another thread, reading it from __dict__, can see it
                value.flags.writeable = False
        else:
            self._check_settable(name)
            if "_built" not in d:
                # a python-control attribute (name, signal names) set now must survive
                # the build
                self._build_system()
        object.__setattr__(self, name, value)

    def __delattr__(self, name):
        self._check_settable(name)
        object.__delattr__(self, name)

    # -- copies ---------------------------------------------------------------------------
    def _arguments(self) -> dict:
        """The constructor arguments that make this model again."""
        params = inspect.signature(type(self).__init__).parameters
        return {p: getattr(self, self._ARGUMENT_ATTRIBUTES.get(p, p))
                for p in params if p != "self"}

    def replace(self, **changes):
        """The same model with some constructor arguments changed (models are immutable).

        Parameters
        ----------
        **changes
            Constructor arguments of the model's class, by name.

        Returns
        -------
        LTIModel
            A new model of the same class.

        Examples
        --------
        >>> from vbictl import SprungMass
        >>> SprungMass(1000.0, 4e5, 2e3).replace(damping=4e3)
        SprungMass(mass=1000, stiffness=400000, damping=4000)
        """
        args = self._arguments()
        unknown = sorted(set(changes) - set(args))
        if unknown:
            raise TypeError(f"{type(self).__name__}.replace() got unknown parameter(s) "
                            f"{unknown}; it takes {sorted(args)}")
        args.update(changes)
        return type(self)(**args)

    def _changed_state(self, args) -> dict:
        """python-control's attributes (signal names, ``dt``...) and a user's own, where
        they differ from those of the model ``args`` make, built (``self`` is built).

        A build of that model (~0.1 ms) is the reference: it is what unpickling remakes,
        however the attributes were changed (``update_names``, assignment, in place).
        """
        made = _rebuild(type(self), args)
        made._build_system()
        remade, missing = vars(made), object()
        return {key: value for key, value in vars(self).items()
                if key not in self._locked and key not in _REMADE
                and not _same(value, remade.get(key, missing))}

    def __reduce__(self):
        # The constructor makes the copy (copy.copy too), so its parameters are checked and
        # frozen again; the state is only what the arguments do not remake, so an
        # unchanged model pickles as its arguments alone.
        args = self._arguments()
        if not self.__dict__.get("_built"):
            return _rebuild, (type(self), args)
        args["name"] = self.name
        state = self._changed_state(args)
        remake = (_rebuild, (type(self), args))
        return remake + (state,) if state else remake

    def __setstate__(self, state):
        # through __setattr__: builds the system first (else the build would overwrite
        # the state), and never sets a read-only attribute
        for key, value in state.items():
            setattr(self, key, value)

    def __deepcopy__(self, memo):
        # What __init__ set is read-only, so the copy shares it; python-control's own
        # (mutable) attributes are copied, as its deepcopy-based copy() expects.
        self._build_system()
        new = object.__new__(type(self))
        locked = self._locked
        new.__dict__.update({key: value if key in locked else copy.deepcopy(value, memo)
                             for key, value in self.__dict__.items()})
        return new


for _name in _python_control_attributes():
    setattr(LTIModel, _name, _BuiltOnRead(_name))
