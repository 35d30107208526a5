"""How an output was made: engine version, a hash of the engine source, package versions."""

from __future__ import annotations

import hashlib
import importlib.metadata
import platform
from functools import lru_cache
from pathlib import Path

from . import __version__

PACKAGE_ROOT = Path(__file__).resolve().parent
RECORDED_PACKAGES = ("numpy", "numba", "llvmlite", "scipy", "xarray", "netCDF4", "pandas")


@lru_cache(maxsize=1)
def engine_source_hash() -> str:
    """SHA-256 over every Python source file of the package (path and content), in path order.

    The workflow passes it as a param of the simulation rule, so any change to the engine reruns
    the simulations (Snakemake does not track imported modules by itself).
    """
    digest = hashlib.sha256()
    for path in sorted(PACKAGE_ROOT.rglob("*.py")):
        digest.update(path.relative_to(PACKAGE_ROOT).as_posix().encode())
        digest.update(b"\0")
        digest.update(path.read_bytes())
        digest.update(b"\0")
    return digest.hexdigest()


def package_versions() -> dict[str, str]:
    versions = {"python": platform.python_version()}
    for name in RECORDED_PACKAGES:
        try:
            versions[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return versions


def engine_version() -> str:
    return __version__
