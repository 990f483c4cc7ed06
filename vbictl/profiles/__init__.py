"""Road profiles: the :class:`Profile` type, file formats, roughness indices, ISO 8608
generation and fitting, spectra, band filters, straightedge checks and grinding.

Every public name here is also importable from :mod:`vbictl` directly.
"""

from .profile import Profile
from .spectral import ProfileSpectrum, octave_bands, power_at, profile_psd
from .iso8608 import (ISO8608_BAND, ISO8608_N0, ISO8608Fit, fit_iso8608, iso8608_class,
                      iso8608_classes, iso8608_gd0, iso8608_profile, iso8608_psd,
                      profile_library, scale_to_iri)
from .filters import band_edges, bandpass, bandstop
from .straightedge import StraightedgeCheck, check_straightedge, straightedge_deviation
from .grinding import (DEFAULT_MACHINE, GRIND_METHODS, GrindingInfeasible, GrindingMachine,
                       GrindResult, grind, least_material_depth)
from .io import read_erd, read_profile_csv, write_erd, write_profile_csv
from .roughness import (IRIResult, continuous_iri, hri, iri, iri_gradient, iri_state_transition,
                        mri)

__all__ = ["Profile"]
__all__ += ["read_erd", "write_erd", "read_profile_csv", "write_profile_csv"]
__all__ += ["iri", "continuous_iri", "mri", "hri", "IRIResult", "iri_state_transition",
            "iri_gradient"]
__all__ += ["ProfileSpectrum", "octave_bands", "power_at", "profile_psd"]
__all__ += ["ISO8608_BAND", "ISO8608_N0", "ISO8608Fit", "fit_iso8608", "iso8608_class",
            "iso8608_classes", "iso8608_gd0", "iso8608_profile", "iso8608_psd", "profile_library",
            "scale_to_iri"]
__all__ += ["band_edges", "bandpass", "bandstop"]
__all__ += ["StraightedgeCheck", "check_straightedge", "straightedge_deviation"]
__all__ += ["DEFAULT_MACHINE", "GRIND_METHODS", "GrindingInfeasible", "GrindingMachine",
            "GrindResult", "grind", "least_material_depth"]
