"""Where the compiled plugin lives.

The PyPI LAMMPS launcher (``lmp``) calls every entry point of the group ``lammps.plugins`` and
adds the returned directories to ``LAMMPS_PLUGIN_PATH``; with this package installed (``make
build`` does it, editable) ``lmp`` therefore loads ``granularwetplugin.so`` with no
``plugin load`` line and no environment variable.
"""

import os
from pathlib import Path

_REPO = Path(__file__).resolve().parents[2]


def plugin_dir() -> str:
    """Directory holding ``granularwetplugin.so``: the repository's ``build/``, or the folder
    named by ``GRANULAR_WET_PLUGIN_DIR`` (another build of the same sources, e.g. to test it
    while a long campaign runs on ``build/``'s)."""
    return os.environ.get("GRANULAR_WET_PLUGIN_DIR") or str(_REPO / "build")


def plugin_file() -> Path:
    """Full path of the plugin shared object."""
    return Path(plugin_dir()) / "granularwetplugin.so"
