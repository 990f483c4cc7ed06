"""vbictl: vehicle-bridge interaction and road-profile analysis on python-control.

Import as ``import vbictl as vb``. Names load on first use (PEP 562, as scipy does), so
``import vbictl`` and the ``vbictl`` command start without python-control, scipy, xarray or
matplotlib until something needs them. The public namespace, by layer:

Units
    :mod:`vbictl.units` (``vb.units.ft``, ``vb.units.slinch``...).
Models
    :class:`SimplySupportedBeam`, :class:`ContinuousBeam`, :class:`LumpedBridge`,
    :class:`ModalBridge` (any finite-element model's modes, OpenSeesPy included) (bridges);
    :class:`SprungMass`, :class:`QuarterCar`, :class:`GoldenCar`,
    :class:`MovingForce`, :class:`TwoAxleTruck`, :class:`VehicleGroup` (vehicles).
    Each **is** a ``control.StateSpace`` with named signals, immutable (``.replace(...)``).
Coupling
    :func:`interconnect` -- the coupled, time-varying python-control system.
Profiles
    :class:`Profile`.
Reference data
    :mod:`vbictl.datasets` -- :func:`~vbictl.datasets.fetch` a public reference profile
    (pinned URL and SHA-256, cached), :func:`~vbictl.datasets.load_profile` it in SI.
Simulation
    :func:`crossing_response` -> :class:`CrossingResponse`;
    :func:`batch_crossings` for many parameter sets at once; :func:`start_state`, the
    state a crossing starts from (``start="slope" | "rest" | "equilibrium"``).
Frequency analysis
    :mod:`vbictl.frequency` -- :func:`forcing_frequency`, :func:`forcing_table`,
    :func:`spatial_frequency_response`, :func:`iri_gain`, :func:`response_psd`,
    :func:`frozen_system`, :func:`frequencies_along_span`, :func:`daf_vs_speed`.
Events and traffic
    :mod:`vbictl.events` -- :func:`decoupled_response` (the notes' decoupled method),
    :func:`moving_load_response`, :func:`event_sequence`, :func:`platoon_response`,
    :func:`random_traffic`.
Calibration
    :mod:`vbictl.calibration` -- :func:`calibrate` equivalent-beam factors to a reference,
    :func:`scale_bridge`.
Remedies
    :mod:`vbictl.remedies` -- :func:`grind_for_bridge` -> :class:`BridgeGrindResult`, the
    least machine-cuttable grinding that keeps every vehicle's DAF under a target.
Assessment (the main job, ``vbictl assess``)
    :func:`assess` -> :class:`Assessment`.
Studies
    :mod:`vbictl.studies` -- :class:`Scenario`, :func:`sweep` and :func:`monte_carlo`
    to ``xarray``, :func:`summarize`; dask (``client=``) and resume (``checkpoint=``).
"""

from __future__ import annotations

import importlib

__version__ = "0.1.0.dev0"

# Where each public name lives, in the namespace's order. ``profiles`` and ``frequency``
# export their whole ``__all__`` here (tests/test_namespace.py keeps these lists in step).
_PUBLIC = {
    "vbictl.bridges": ("Bridge", "SimplySupportedBeam", "ContinuousBeam", "LumpedBridge"),
    "vbictl.modal": ("ModalBridge",),
    "vbictl.vehicles": ("Vehicle", "SprungMass", "MovingForce", "QuarterCar", "GoldenCar",
                        "VehicleGroup", "TwoAxleTruck"),
    "vbictl.coupling": ("interconnect",),
    "vbictl.simulate": ("crossing_response", "batch_crossings", "CrossingResponse",
                        "BatchResult", "LiftOffWarning", "time_step_limit", "default_time_step",
                        "notes_euler_response", "start_state"),
    "vbictl.profiles": (
        "Profile", "read_erd", "write_erd", "read_profile_csv", "write_profile_csv", "iri",
        "continuous_iri", "mri", "hri", "IRIResult", "iri_state_transition", "iri_gradient",
        "ProfileSpectrum", "octave_bands", "power_at", "profile_psd", "ISO8608_BAND",
        "ISO8608_N0", "ISO8608Fit", "fit_iso8608", "iso8608_class", "iso8608_classes",
        "iso8608_gd0", "iso8608_profile", "iso8608_psd", "profile_library", "scale_to_iri",
        "band_edges", "bandpass", "bandstop", "StraightedgeCheck", "check_straightedge",
        "straightedge_deviation", "DEFAULT_MACHINE", "GRIND_METHODS", "GrindingInfeasible",
        "GrindingMachine", "GrindResult", "grind", "least_material_depth"),
    "vbictl.frequency": (
        "ResponsePSD", "SpatialFrequencyResponse", "bridge_receptance",
        "critical_speed", "critical_wavelength",
        "forcing_frequency", "forcing_table", "frequencies_along_span", "frozen_system",
        "iri_gain", "response_psd", "rms_contact_force", "spatial_frequency_response",
        "stopband_table", "vehicle_force_response"),
    "vbictl.events": ("decoupled_response", "moving_load_response", "event_sequence",
                      "platoon_response", "random_traffic"),
    "vbictl.calibration": ("calibrate", "CalibrationResult", "CalibrationWarning",
                           "scale_bridge"),
    "vbictl.remedies": ("grind_for_bridge", "BridgeGrindResult"),
    "vbictl.assessment": ("assess", "Assessment"),
    "vbictl.studies": ("Scenario", "sweep", "monte_carlo", "summarize", "daf_vs_speed",
                       "DafSpeedMap", "dominant_wavelengths"),
}
# Submodules reachable as attributes (``vb.units.ft``, ``vb.plotting.crossing_plot``).
_SUBMODULES = ("units", "examples", "datasets", "profiles", "frequency", "events",
               "calibration", "remedies", "studies", "plotting", "bridges", "vehicles",
               "simulate", "coupling", "assessment", "modal", "metrics")
_WHERE = {name: module for module, names in _PUBLIC.items() for name in names}

__all__ = ["units", "examples", "datasets", "events", "calibration", "remedies", "studies"]
__all__ += [name for names in _PUBLIC.values() for name in names]


def __getattr__(name: str):
    if name in _WHERE:
        value = getattr(importlib.import_module(_WHERE[name]), name)
    elif name in _SUBMODULES:
        value = importlib.import_module(f"{__name__}.{name}")
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value  # once loaded, a plain attribute
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__) | set(_SUBMODULES))
