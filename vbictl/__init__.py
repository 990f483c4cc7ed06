"""vbictl: vehicle-bridge interaction and road-profile analysis on python-control.

Import as ``import vbictl as vb``. The public namespace, by layer:

Units
    :mod:`vbictl.units` (``vb.units.ft``, ``vb.units.slinch``...).
Models
    :class:`SimplySupportedBeam`, :class:`ContinuousBeam`, :class:`LumpedBridge` (bridges);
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
    :func:`batch_crossings` for many parameter sets at once.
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

from . import examples, units
from .bridges import Bridge, ContinuousBeam, LumpedBridge, SimplySupportedBeam
from . import profiles
from .profiles import *  # noqa: F401,F403  (the profile toolkit's public names)
from . import datasets
from .vehicles import (GoldenCar, MovingForce, QuarterCar, SprungMass, TwoAxleTruck, Vehicle,
                       VehicleGroup)
from .simulate import (BatchResult, CrossingResponse, LiftOffWarning, batch_crossings,
                       crossing_response, default_time_step, notes_euler_response,
                       time_step_limit)
from .coupling import interconnect
from . import events
from .events import (decoupled_response, event_sequence, moving_load_response,
                     platoon_response, random_traffic)
from . import calibration
from .calibration import CalibrationResult, calibrate, scale_bridge
from . import frequency
from .frequency import *  # noqa: F401,F403  (frequency-domain tools, issue 4)
from . import remedies
from .remedies import BridgeGrindResult, grind_for_bridge
from .assessment import Assessment, assess
from . import studies
from .studies import Scenario, monte_carlo, summarize, sweep

__version__ = "0.1.0.dev0"

__all__ = [
    "units", "examples", "datasets", "Bridge", "SimplySupportedBeam", "ContinuousBeam",
    "LumpedBridge", "Vehicle", "SprungMass",
    "MovingForce", "QuarterCar", "GoldenCar", "interconnect", "crossing_response",
    "batch_crossings", "CrossingResponse", "BatchResult", "LiftOffWarning", "time_step_limit",
    "default_time_step", "notes_euler_response",
] + list(profiles.__all__)
__all__ += list(frequency.__all__)
__all__ += ["VehicleGroup", "TwoAxleTruck", "events", "decoupled_response",
            "moving_load_response", "event_sequence", "platoon_response", "random_traffic"]
__all__ += ["calibration", "calibrate", "CalibrationResult", "scale_bridge"]
__all__ += ["remedies", "grind_for_bridge", "BridgeGrindResult"]
__all__ += ["assess", "Assessment"]
__all__ += ["studies", "Scenario", "sweep", "monte_carlo", "summarize"]
