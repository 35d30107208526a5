"""Warm numba's on-disk cache (the same as `saltation compile`, with the workflow's interpreter)."""
import os

os.environ["NUMBA_NUM_THREADS"] = "1"

import studylib

studylib.redirect_log(snakemake)

from saltation.provenance import engine_source_hash
from saltation.warmup import compile_kernels

seconds = compile_kernels()
print(f"numba kernels compiled and cached in {seconds:.1f} s for engine {engine_source_hash()[:12]}")
