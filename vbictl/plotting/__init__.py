"""Figures for every vbictl result type (the only layer that imports matplotlib).

One private module per topic; everything public is re-exported here.
"""

from ._crossing import crossing_plot
from ._events import decoupled_plot, moving_load_plot, sequence_plot
from ._calibration import calibration_plot
from ._profiles import grind_plot, iri_plot, profile_plot, spectrum_plot, straightedge_plot
from ._remedies import bridge_grind_plot
from ._assess import assessment_figures, write_assessment_report
from ._frequency import (
    daf_vs_speed_plot,
    frequencies_along_span_plot,
    response_psd_plot,
    spatial_bode_plot,
    spatial_response_plot,
)

__all__: list[str] = ["crossing_plot"]
__all__ += [
    "daf_vs_speed_plot",
    "frequencies_along_span_plot",
    "response_psd_plot",
    "spatial_bode_plot",
    "spatial_response_plot",
]
__all__ += ["grind_plot", "iri_plot", "profile_plot", "spectrum_plot", "straightedge_plot"]
__all__ += ["bridge_grind_plot"]
__all__ += ["assessment_figures", "write_assessment_report"]
__all__ += ["decoupled_plot", "moving_load_plot", "sequence_plot"]
__all__ += ["calibration_plot"]
