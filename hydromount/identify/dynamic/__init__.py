"""Dynamic identification: fit entries of a parameter set to measured time histories and spectra.

``fit_dynamic(params, measured, free, ...)`` → :class:`DynamicFit` (``.to_dict()``,
``.summary()``, ``.to_params()``, ``.plot()``).  It sits on :mod:`hydromount.simulate` and
:mod:`hydromount.compare`: the residuals are the comparator's, so a fit and a later
``hydromount compare`` agree.  See ``docs/dynamic-identification.md``.
"""

from .fit import CORRELATION_LIMIT, DEFAULT_SPECTRUM_NOISE, fit_dynamic
from .names import default_bounds, lmfit_name, parse_bounds, parse_noise
from .result import DynamicFit

__all__ = [
    "CORRELATION_LIMIT",
    "DEFAULT_SPECTRUM_NOISE",
    "DynamicFit",
    "default_bounds",
    "fit_dynamic",
    "lmfit_name",
    "parse_bounds",
    "parse_noise",
]
