"""``trilayer``: the short name of the project's Python package, so that
``python -m trilayer fit experiments.toml`` and ``from trilayer import fit`` work; everything is
:mod:`trilayer_sweep` (docs/sweep.md, docs/fit.md)."""

from trilayer_sweep import *  # noqa: F403
from trilayer_sweep import __all__ as _sweep_all
from trilayer_sweep.fit import FitError, fit, load_fit_file
from trilayer_sweep.fit_report import write_outputs
from trilayer_sweep.ssp import check_ssv, read_ssv, write_ssv

__all__ = [*_sweep_all, "fit", "load_fit_file", "FitError", "write_outputs", "read_ssv", "write_ssv", "check_ssv"]
