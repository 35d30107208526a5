import shutil

import numpy as np
import pytest
import yaml
from support import TINY, copy_workflow, snakemake

from saltation import RunParameters


@pytest.fixture
def default_params():
    return RunParameters()


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


@pytest.fixture(scope="session")
def tiny_study(tmp_path_factory):
    """The whole study on the tiny configuration (about a minute on 2 cores), run once for every
    test that reads its outputs: the smoke tests of the figures (so the fast lane runs it too) and
    the tests marked ``workflow``."""
    workdir = copy_workflow(tmp_path_factory.mktemp("study"))
    shutil.copy(TINY, workdir / "tiny.yaml")
    snakemake(workdir, "-j2", "--configfile", "tiny.yaml")
    return workdir


@pytest.fixture(scope="session")
def tiny():
    return yaml.safe_load(TINY.read_text())
