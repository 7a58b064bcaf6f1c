"""GRANULAR-WET analysis tools and helpers for the granular/wet LAMMPS plugin."""

from .plugin_path import plugin_dir, plugin_file

__all__ = ["plugin_dir", "plugin_file"]
