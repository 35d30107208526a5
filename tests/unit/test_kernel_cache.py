"""numba's cache is discarded when any kernel source changes, not only the kernel's own file."""

import pytest

from saltation.jit import CACHE_STAMP_NAME, discard_stale_kernel_cache, kernel_sources_hash


def make_package(root):
    (root / "impl").mkdir(parents=True)
    (root / "jit.py").write_text("FLAGS = 1\n")
    (root / "impl" / "caller.py").write_text("@kernel\ndef advance(): return callee()\n")
    (root / "impl" / "callee.py").write_text("@kernel\ndef callee(): return 1\n")
    (root / "cli.py").write_text("print('no kernels here')\n")
    cache = root / "impl" / "__pycache__"
    cache.mkdir()
    (cache / "caller.advance-1.py311.nbi").write_bytes(b"index")
    (cache / "caller.advance-1.py311.1.nbc").write_bytes(b"code")
    return cache


def test_a_changed_callee_discards_the_cached_caller(tmp_path):
    cache = make_package(tmp_path)
    discard_stale_kernel_cache(tmp_path)  # the first import stamps the cache
    (cache / "caller.advance-1.py311.nbi").write_bytes(b"index")  # numba writes the kernel again

    (tmp_path / "impl" / "callee.py").write_text("@kernel\ndef callee(): return 2\n")
    removed = discard_stale_kernel_cache(tmp_path)

    assert removed
    assert not list(cache.glob("*.nb[ic]"))
    assert (tmp_path / "__pycache__" / CACHE_STAMP_NAME).read_text().strip() == kernel_sources_hash(tmp_path)


def test_unchanged_sources_keep_the_cache(tmp_path):
    cache = make_package(tmp_path)
    discard_stale_kernel_cache(tmp_path)
    (cache / "caller.advance-1.py311.nbi").write_bytes(b"index")

    removed = discard_stale_kernel_cache(tmp_path)

    assert not removed
    assert (cache / "caller.advance-1.py311.nbi").exists()


def test_a_file_without_kernels_does_not_enter_the_hash(tmp_path):
    make_package(tmp_path)
    before = kernel_sources_hash(tmp_path)

    (tmp_path / "cli.py").write_text("print('changed')\n")

    assert kernel_sources_hash(tmp_path) == before


FRESH_OR_CACHED = """
import hashlib
from saltation import RunParameters
from saltation.simulation import simulate
p = RunParameters(bed_model="regular", shields=0.4, integrator="adaptive", group_target_saltations=300,
                  group_max_time=1.0, pilot_saltations=300, domain_length_over_d=60)
r = simulate(p)
print(hashlib.sha256(r.pilot.tracker.hop_records().tobytes() + r.group.tracker.hop_records().tobytes()).hexdigest())
"""


@pytest.mark.slow  # compiles the whole engine into an empty numba cache
def test_a_freshly_compiled_engine_and_its_cached_code_give_the_same_hops(tmp_path):
    # arrange: an empty numba cache, so that the first process compiles and the second loads the cache
    import os
    import subprocess
    import sys

    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba-cache"))
    # act
    runs = [
        subprocess.run([sys.executable, "-c", FRESH_OR_CACHED], env=env, capture_output=True, text=True, check=True)
        for _ in range(2)
    ]
    # assert: the cache was written by the first and the same seed gave the same hops in both
    assert list((tmp_path / "numba-cache").rglob("*.nbc"))
    assert runs[0].stdout.strip() == runs[1].stdout.strip()
