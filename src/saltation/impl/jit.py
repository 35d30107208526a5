"""One place for the jit flags (as PyMPDATA's Options): every kernel is compiled the same way.

``error_model="numpy"`` keeps division free of Python's ZeroDivisionError checks (which roughly
double the cost of a small arithmetic kernel); ``fastmath`` lets LLVM reassociate and vectorise;
``cache`` writes the machine code next to the source so later processes skip compilation.
"""

import numba

JIT_FLAGS = dict(fastmath=True, error_model="numpy", cache=True, nogil=True)


def kernel(function):
    """Decorator: compile ``function`` with the project's flags."""
    return numba.njit(**JIT_FLAGS)(function)
