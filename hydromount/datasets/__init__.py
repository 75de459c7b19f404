"""Readers and writers of hydromount's file formats, the paper's parameter sets, synthetic data.

This subpackage is the one place that touches files (see ``docs/formats.md``).
"""

from .paramfile import BUILTIN_SETS, builtin_params, load_params, read_toml, save_params, write_toml
from .table import RawTable, read_table

__all__ = [
    "BUILTIN_SETS",
    "RawTable",
    "builtin_params",
    "load_params",
    "read_table",
    "read_toml",
    "save_params",
    "write_toml",
]
