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
  pickle. A model deep-copies by sharing its read-only arrays, and pickles as its
  constructor arguments (dask ships models to workers that way).
* ``StateSpace.__init__`` costs about 0.1 ms -- as much as one batched crossing -- so the
  python-control part is built on first use: the crossing engine and the sweeps read only
  the physical parameters and never pay for it. Every attribute python-control's
  ``StateSpace.__init__`` sets (``A``... ``name``, ``input_index``, ``updfcn``...; read off
  a probe system, so for the installed version) gets a non-data descriptor here that builds
  the system when first read; once built, the instance's own values win and are read at
  full speed. (A ``__getattr__`` would do it too, but would slow every attribute access.)
"""

from __future__ import annotations

import copy
import inspect

import control as ct
import numpy as np

__all__ = ["LTIModel", "indexed"]

_MATRICES = ("A", "B", "C", "D")
_ALSO_LOCKED = frozenset(_MATRICES + ("_locked",))


def indexed(name: str, count: int) -> list[str]:
    """Signal names ``name`` (one) or ``name[0]``, ``name[1]``... (several)."""
    return [name] if count == 1 else [f"{name}[{i}]" for i in range(count)]


def _rebuild(cls, arguments):
    # module level, so that pickle can name it
    return cls(**arguments)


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
        """Build the python-control part once; False while building or before ``_finish``."""
        d = self.__dict__
        if d.get("_built"):
            return True
        if d.get("_building") or "_locked" not in d:
            return False
        d["_building"] = True
        try:
            A, B, C, D, labels = self._system()
            ct.StateSpace.__init__(self, A, B, C, D, name=d["_given_name"], **labels)
        finally:
            del d["_building"]
        for key in _MATRICES:
            d[key].flags.writeable = False
        d["_built"] = True
        return True

    # -- immutability ---------------------------------------------------------------------
    def _check_settable(self, name: str) -> None:
        d = self.__dict__
        if name in d.get("_locked", ()) and not d.get("_building"):
            raise AttributeError(
                f"{type(self).__name__}.{name} is read-only: a vbictl model is immutable; "
                f"make a changed one with .replace(...)")

    def __setattr__(self, name, value):
        d = self.__dict__
        if "_locked" in d and "_building" not in d:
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

    def __reduce__(self):
        args = self._arguments()
        if self.__dict__.get("_built"):
            args["name"] = self.name
        return _rebuild, (type(self), args)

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
