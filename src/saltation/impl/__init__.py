"""Numba kernels. Everything here is a plain module-level njit function, so that numba's on-disk
cache (``cache=True``) is hit by every simulation job after the workflow's compile rule."""
