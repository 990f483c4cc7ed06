"""vbictl: vehicle-bridge interaction and road-profile analysis on python-control.

Import as ``import vbictl as vb``. Names load on first use (PEP 562, as scipy does), so
``import vbictl`` and the ``vbictl`` command start without python-control, scipy, xarray or
matplotlib until something needs them. Every public name, by layer, in the order of
``__all__`` (DESIGN.md 1: data flows down this list):

Submodules
    :mod:`~vbictl.units` (``vb.units.ft``, ``vb.units.slinch``...), :mod:`~vbictl.examples`
    (the study notes' parameter sets), :mod:`~vbictl.datasets` (public reference profiles,
    pinned and cached), :mod:`~vbictl.events`, :mod:`~vbictl.calibration`,
    :mod:`~vbictl.remedies`, :mod:`~vbictl.studies`; and, outside ``__all__`` so that
    ``from vbictl import *`` loads no matplotlib, :mod:`~vbictl.plotting`.
Models (each **is** a ``control.StateSpace`` with named signals, immutable)
    :class:`Bridge`, :class:`SimplySupportedBeam`, :class:`ContinuousBeam`,
    :class:`LumpedBridge`, :class:`ModalBridge`; :class:`Vehicle`, :class:`SprungMass`,
    :class:`MovingForce`, :class:`QuarterCar`, :class:`GoldenCar`, :class:`VehicleGroup`,
    :class:`TwoAxleTruck`.
Coupling
    :func:`interconnect`.
Profiles
    :class:`Profile`; :func:`read_erd`, :func:`write_erd`, :func:`read_profile_csv`,
    :func:`write_profile_csv`; :func:`iri`, :func:`continuous_iri`, :func:`mri`,
    :func:`hri`, :class:`IRIResult`, :func:`iri_state_transition`, :func:`iri_gradient`;
    :class:`ProfileSpectrum`, :func:`octave_bands`, :func:`power_at`, :func:`profile_psd`;
    :data:`ISO8608_BAND`, :data:`ISO8608_N0`, :class:`ISO8608Fit`, :func:`fit_iso8608`,
    :func:`iso8608_class`, :func:`iso8608_classes`, :func:`iso8608_gd0`,
    :func:`iso8608_profile`, :func:`iso8608_psd`, :func:`profile_library`,
    :func:`scale_to_iri`; :func:`band_edges`, :func:`bandpass`, :func:`bandstop`;
    :class:`StraightedgeCheck`, :func:`check_straightedge`, :func:`straightedge_deviation`;
    :data:`DEFAULT_MACHINE`, :data:`GRIND_METHODS`, :class:`GrindingInfeasible`,
    :class:`GrindingMachine`, :class:`GrindResult`, :func:`grind`,
    :func:`least_material_depth`.
Metrics
    :func:`static_reference`, :data:`DAF_WINDOWS`, :data:`DAF_SENSES`, :data:`AASHTO_IM`.
Frequency analysis (pure LTI)
    :class:`ResponsePSD`, :class:`SpatialFrequencyResponse`, :func:`bridge_receptance`,
    :func:`critical_speed`, :func:`critical_wavelength`, :func:`forcing_frequency`,
    :func:`forcing_table`, :func:`frequencies_along_span`, :func:`frozen_system`,
    :func:`iri_gain`, :func:`response_psd`, :func:`rms_contact_force`,
    :func:`spatial_frequency_response`, :func:`stopband_table`,
    :func:`vehicle_force_response`.
Simulation
    :func:`crossing_response` -> :class:`CrossingResponse`; :func:`batch_crossings` ->
    :class:`BatchResult`; :class:`LiftOffWarning`, :class:`StartOnSpanWarning`,
    :func:`time_step_limit`, :func:`default_time_step`, :func:`notes_euler_response`,
    :func:`start_state`.
Events and traffic
    :func:`decoupled_response` -> :class:`DecoupledResponse`, :func:`moving_load_response`
    -> :class:`MovingLoadResponse`, :func:`event_sequence` -> :class:`SequenceResponse`,
    :func:`platoon_response` (a :class:`CrossingResponse`), :func:`random_traffic` ->
    :class:`Traffic`.
Calibration
    :func:`calibrate` -> :class:`CalibrationResult`, :class:`CalibrationWarning`,
    :func:`scale_bridge`.
Remedies
    :func:`grind_for_bridge` -> :class:`BridgeGrindResult`.
Studies
    :class:`Scenario`, :func:`sweep`, :func:`monte_carlo`, :func:`summarize`;
    :func:`daf_vs_speed` -> :class:`DafSpeedMap`, :func:`dominant_wavelengths`.
Assessment (the main job, ``vbictl assess``)
    :func:`assess` -> :class:`Assessment` of :class:`TrackAssessment`.
"""

from __future__ import annotations

import importlib

__version__ = "0.1.0.dev0"

# Where each public name lives, in the namespace's order. ``profiles`` and ``frequency``
# export their whole ``__all__`` here (tests/test_namespace.py keeps these lists in step);
# every result class a public function returns is exported beside it.
_PUBLIC = {
    "vbictl.bridges": ("Bridge", "SimplySupportedBeam", "ContinuousBeam", "LumpedBridge"),
    "vbictl.modal": ("ModalBridge",),
    "vbictl.vehicles": ("Vehicle", "SprungMass", "MovingForce", "QuarterCar", "GoldenCar",
                        "VehicleGroup", "TwoAxleTruck"),
    "vbictl.coupling": ("interconnect",),
    "vbictl.profiles": (
        "Profile", "read_erd", "write_erd", "read_profile_csv", "write_profile_csv", "iri",
        "continuous_iri", "mri", "hri", "IRIResult", "iri_state_transition", "iri_gradient",
        "ProfileSpectrum", "octave_bands", "power_at", "profile_psd", "ISO8608_BAND",
        "ISO8608_N0", "ISO8608Fit", "fit_iso8608", "iso8608_class", "iso8608_classes",
        "iso8608_gd0", "iso8608_profile", "iso8608_psd", "profile_library", "scale_to_iri",
        "band_edges", "bandpass", "bandstop", "StraightedgeCheck", "check_straightedge",
        "straightedge_deviation", "DEFAULT_MACHINE", "GRIND_METHODS", "GrindingInfeasible",
        "GrindingMachine", "GrindResult", "grind", "least_material_depth"),
    "vbictl.metrics": ("static_reference", "DAF_WINDOWS", "DAF_SENSES", "AASHTO_IM"),
    "vbictl.frequency": (
        "ResponsePSD", "SpatialFrequencyResponse", "bridge_receptance", "critical_speed",
        "critical_wavelength", "forcing_frequency", "forcing_table", "frequencies_along_span",
        "frozen_system", "iri_gain", "response_psd", "rms_contact_force",
        "spatial_frequency_response", "stopband_table", "vehicle_force_response"),
    "vbictl.simulate": ("crossing_response", "batch_crossings", "CrossingResponse",
                        "BatchResult", "LiftOffWarning", "StartOnSpanWarning", "time_step_limit",
                        "default_time_step", "notes_euler_response", "start_state"),
    "vbictl.events": ("decoupled_response", "DecoupledResponse", "moving_load_response",
                      "MovingLoadResponse", "event_sequence", "platoon_response",
                      "SequenceResponse", "random_traffic", "Traffic"),
    "vbictl.calibration": ("calibrate", "CalibrationResult", "CalibrationWarning",
                           "scale_bridge"),
    "vbictl.remedies": ("grind_for_bridge", "BridgeGrindResult"),
    "vbictl.studies": ("Scenario", "sweep", "monte_carlo", "summarize", "daf_vs_speed",
                       "DafSpeedMap", "dominant_wavelengths"),
    "vbictl.assessment": ("assess", "Assessment", "TrackAssessment"),
}
# Submodules reachable as attributes (``vb.units.ft``, ``vb.plotting.crossing_plot``).
_SUBMODULES = ("units", "examples", "datasets", "profiles", "frequency", "events",
               "calibration", "remedies", "studies", "plotting", "bridges", "vehicles",
               "simulate", "coupling", "assessment", "modal", "metrics")
_WHERE = {name: module for module, names in _PUBLIC.items() for name in names}

# Built once, in the docstring's order: the submodules, then each layer's names.
__all__ = ["units", "examples", "datasets", "events", "calibration", "remedies", "studies",
           *(name for names in _PUBLIC.values() for name in names)]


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
