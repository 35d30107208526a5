"""One place for the jit flags (as PyMPDATA's Options): every kernel is compiled the same way.

It sits at the bottom of the package, importing nothing of it, so that the physics formulae
(``physics/``), the kernels (``impl/``) and the analyses (``analysis/``) all depend on it and on
nothing above them.

``error_model="numpy"`` keeps division free of Python's ZeroDivisionError checks (which roughly
double the cost of a small arithmetic kernel); ``fastmath`` lets LLVM reassociate and vectorise;
``cache`` writes the machine code next to the source so later processes skip compilation;
``nogil`` lets the workflow run two simulations in two threads of one process.

numba judges a cached kernel fresh by its *own* file's time stamp and size only: a kernel whose
callee in another file changed (``advance`` after an edit of ``bed_contact.py``) would load the old
machine code and run the old physics without a word. So on import the package hashes every source
file that defines kernels and discards the whole kernel cache when that hash differs from the one
the cache was built with (``discard_stale_kernel_cache``).
"""

import hashlib
from pathlib import Path

import numba

JIT_FLAGS = dict(fastmath=True, error_model="numpy", cache=True, nogil=True)

PACKAGE_ROOT = Path(__file__).resolve().parent
CACHE_STAMP_NAME = "kernel-sources.sha256"  # in the package's top __pycache__
CACHE_SUFFIXES = (".nbi", ".nbc")  # numba's index and data files


def kernel_sources_hash(root: Path = PACKAGE_ROOT) -> str:
    """SHA-256 over the path and content of every source file under ``root`` that defines kernels
    (and of this file, whose flags every kernel is compiled with), in path order."""
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        source = path.read_bytes()
        if path.name == "jit.py" or b"@kernel" in source:
            digest.update(path.relative_to(root).as_posix().encode() + b"\0" + source + b"\0")
    return digest.hexdigest()


def discard_stale_kernel_cache(root: Path = PACKAGE_ROOT) -> bool:
    """Remove numba's cache files under ``root`` if they were built from other kernel sources than
    today's; True when something was removed. A read-only installation is left as it is (numba
    then caches nothing there either)."""
    current = kernel_sources_hash(root)
    stamp = root / "__pycache__" / CACHE_STAMP_NAME
    try:
        if stamp.is_file() and stamp.read_text().strip() == current:
            return False
        removed = False
        for path in root.rglob("*"):
            if path.suffix in CACHE_SUFFIXES and path.parent.name == "__pycache__":
                path.unlink(missing_ok=True)
                removed = True
        stamp.parent.mkdir(exist_ok=True)
        temporary = stamp.with_suffix(".tmp")
        temporary.write_text(current + "\n")
        temporary.replace(stamp)
        return removed
    except OSError:
        return False


discard_stale_kernel_cache()


def kernel(function):
    """Decorator: compile ``function`` with the project's flags."""
    return numba.njit(**JIT_FLAGS)(function)


def kernel_inlined(function):
    """Decorator: the project's flags, the kernel's body copied into each caller by numba itself
    (``inline="always"``), so that LLVM optimises it with the caller's arithmetic as one function,
    as if it were written out there. fastmath lets LLVM reassociate across the whole function, so a
    piece of arithmetic moved out of a kernel into an ordinary callee may round differently; inlined
    it keeps its bits (impl/integrator.py: RK4's stages, shared by both steps)."""
    return numba.njit(inline="always", **JIT_FLAGS)(function)


EXACT_JIT_FLAGS = dict(JIT_FLAGS, fastmath=False)


def kernel_exact(function):
    """Decorator: the project's flags without fastmath, for a kernel that must give the same bits as
    the numpy expression it replaces (the same IEEE operations in the same order, none fused)."""
    return numba.njit(**EXACT_JIT_FLAGS)(function)
