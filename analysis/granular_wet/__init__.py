"""GRANULAR-WET analysis tools and helpers for the granular/wet LAMMPS plugin."""

from importlib.metadata import PackageNotFoundError, version

from .plugin_path import plugin_dir, plugin_file
from .session import lammps

try:
    __version__ = version("granular-wet")    # pyproject.toml's, once installed (make build)
except PackageNotFoundError:    # imported from a checkout that was never installed
    __version__ = "unknown"

__all__ = ["lammps", "plugin_dir", "plugin_file", "__version__"]
