"""Fuzz of the study's config: a bad value in any section fails the dry run before any job, with a
one-line message naming the config key (the JSON schema's path or the engine check's 'config key ...')
and no traceback; a value the dry run accepts is one the engine declares valid.

Each case is a whole ``snakemake -n`` in a copy of the workflow (a few seconds), so: a fixed list that
covers every config section, and a handful of hypothesis examples over every engine key."""

from __future__ import annotations

import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import jsonschema
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from saltation.study_config import ENGINE_SECTIONS

REPO = Path(__file__).resolve().parents[2]
CONFIG = yaml.safe_load((REPO / "config.yaml").read_text())
# What the engine declares for each of its parameters (generated from src/saltation/parameters.py)
DECLARED = yaml.safe_load((REPO / "workflow" / "schemas" / "engine_parameters.schema.yaml").read_text())["$defs"][
    "parameters"
]
# Snakemake's header of an error raised while it parses the workflow; the message follows on the next line
ERROR_HEADER = re.compile(r'WorkflowError in file ".*", line \d+:')


@pytest.fixture(scope="module")
def workdir():
    with tempfile.TemporaryDirectory() as folder:
        target = Path(folder)
        shutil.copy(REPO / "Snakefile", target)
        shutil.copytree(REPO / "workflow", target / "workflow", ignore=shutil.ignore_patterns("__pycache__"))
        shutil.copytree(REPO / "profiles", target / "profiles")
        yield target


def dry_run(workdir: Path, path: tuple, value) -> subprocess.CompletedProcess:
    """``snakemake -n`` with config[path] = value (an int index appends to a list)."""
    cfg = yaml.safe_load((REPO / "config.yaml").read_text())
    node = cfg
    for key in path[:-1]:
        node = node[key]
    if isinstance(node, list) and path[-1] == len(node):
        node.append(value)
    else:
        node[path[-1]] = value
    (workdir / "config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False, allow_unicode=True))
    return subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "engine_cache"],
        cwd=workdir,
        capture_output=True,
        text=True,
        timeout=300,
        env=dict(os.environ),
    )


def names_the_key(text: str, path: tuple) -> bool:
    """The schema names a key as ['a']['b'], the engine check as config key 'a.b' (a list item: 'a.b')."""
    keys = [k for k in path if isinstance(k, str)]
    dotted = ".".join(keys)
    schema_path = "".join(f"['{k}']" if isinstance(k, str) else f"[{k}]" for k in path)
    calibration = path[0] == "calibration" and len(path) == 4  # calibration.cases[i].key
    if calibration:
        dotted = f"calibration.cases[{path[2]}].{path[3]}"
    return dotted in text or schema_path in text


def outcome(workdir: Path, path: tuple, value) -> str | None:
    """The dry run's verdict on config[path] = value: None if it accepts the value, else its one-line
    error message. Either way no traceback and no job."""
    proc = dry_run(workdir, path, value)
    text = proc.stdout + proc.stderr
    case = f"{path} = {value!r}"
    assert "Traceback" not in text, f"{case}: a traceback\n{text[-3000:]}"
    assert not (workdir / "results").exists(), f"{case}: a job ran"
    if proc.returncode == 0:
        return None
    message = error_message(text)
    assert message is not None, f"{case}: no one-line WorkflowError\n{text[-3000:]}"
    return message


def error_message(text: str) -> str | None:
    """The message of Snakemake's 'WorkflowError in file ...:' report, if it is one line: what follows
    it is Snakemake's list of where it was raised ('  File ...'), or nothing."""
    lines = text.splitlines() + [""]
    header = next((i for i, line in enumerate(lines) if ERROR_HEADER.fullmatch(line)), None)
    if header is None or not lines[header + 1].strip():
        return None
    after = lines[header + 2] if header + 2 < len(lines) else ""
    return lines[header + 1] if not after.strip() or after.startswith("  File ") else None


def assert_refused(workdir: Path, path: tuple, value) -> None:
    message = outcome(workdir, path, value)
    assert message is not None, f"{path} = {value!r} was accepted"
    assert names_the_key(message, path), f"{path} = {value!r}: the key is not named in {message!r}"


def declared_problem(path: tuple, value) -> str | None:
    """Why a value the study accepted for an engine key is not one the engine declares (its type,
    range or choices), or None; a NaN passes JSON schema's bounds, so finiteness is checked apart."""
    if isinstance(value, float) and not math.isfinite(value):
        return "not finite"
    try:
        jsonschema.validate(value, DECLARED[path[-1]])
    except jsonschema.ValidationError as err:
        return err.message
    return None


# one bad value per section, of every kind: relational, NaN, huge, text, below a bound, resource limits
FIXED = [
    (("physics", "energy_slope"), 0.09),  # with the sweep's shields 0.06 the flow is 1.1 d deep
    (("extensions", "turbulence_intensity_u"), math.nan),  # NaN passes the schema; the engine refuses it
    (("geometry", "domain_length_over_d"), 10**9),
    (("hops", "max_contacts_without_saltation"), "many"),
    (("bed_models", "irregular", "repose_angle_deg"), 20.0),
    (("numerics", "dt"), 1e-8),  # too many particle-steps
    (("mixed_flow", "numerics", "group_max_time"), 50_000.0),  # 13 coupled runs: too many particle-steps
    (("sweep", "shields", len(CONFIG["sweep"]["shields"])), 2.0),
    (("sweep", "seeds"), 10**9),  # would list 27e9 runs
    (("calibration", "cases", 0, "bed_restitution_normal"), 0.0),
    (("analysis", "velocity_pdf", "bin_width"), 1e-9),  # 2e9 bins in an aggregation after every run
]


@pytest.mark.workflow
@pytest.mark.parametrize("path, value", FIXED, ids=[".".join(map(str, p)) for p, _ in FIXED])
def test_a_bad_value_in_any_section_fails_the_dry_run_naming_the_key(workdir, path, value):
    assert_refused(workdir, path, value)


ENGINE_KEYS = [(section, key) for section in ENGINE_SECTIONS for key in CONFIG[section]]
ENGINE_KEYS += [("bed_models", bed, key) for bed, block in CONFIG["bed_models"].items() for key in block]
BAD = st.one_of(
    st.sampled_from([math.inf, -math.inf, math.nan, -1, 0, 1e300, "", "x", None, True, [1], {"a": 1}]),
    st.floats(max_value=-1e-9),
)


def test_every_engine_key_has_a_declaration_to_judge_an_accepted_value_by():
    assert [path for path in ENGINE_KEYS if path[-1] not in DECLARED] == []


@pytest.mark.workflow
@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.sampled_from(ENGINE_KEYS), BAD)
def test_hypothesis_a_bad_engine_value_is_refused_naming_the_key_or_is_a_valid_one(workdir, path, value):
    message = outcome(workdir, path, value)
    if message is None:  # accepted: it must be a value the engine allows (e.g. 0 where 0 is allowed)
        problem = declared_problem(path, value)
        assert problem is None, f"{path} = {value!r} was accepted: {problem}"
    else:
        assert names_the_key(message, path), f"{path} = {value!r}: the key is not named in {message!r}"


# The judges themselves, on texts and values made here (no Snakemake)
SCHEMA_REFUSAL = """WorkflowError in file "/w/Snakefile", line 24:
Error validating config file: config key 'physics.grain_diameter': inf is greater than the maximum of 0.2
  File "/w/Snakefile", line 24, in <module>
Using workflow specific profile profiles/default for setting default command line arguments.
"""


def test_the_message_is_the_line_after_snakemake_s_header():
    assert error_message(SCHEMA_REFUSAL) == (
        "Error validating config file: config key 'physics.grain_diameter': inf is greater than the maximum of 0.2"
    )


def test_a_message_of_several_lines_or_no_workflow_error_is_no_message():
    several = SCHEMA_REFUSAL.replace("0.2\n", "0.2\nand a second line\n")
    other = SCHEMA_REFUSAL.replace("WorkflowError", "KeyError")
    assert error_message(several) is None
    assert error_message(other) is None


@pytest.mark.parametrize("value", [math.inf, math.nan, None, True, "x", 0.5, 10])
def test_a_value_outside_the_declaration_has_a_problem(value):
    assert declared_problem(("physics", "grain_diameter"), value) is not None


@pytest.mark.parametrize("path, value", [(("physics", "added_mass_coefficient"), 0), (("numerics", "dt"), 1e-4)])
def test_a_value_inside_the_declaration_has_none(path, value):
    assert declared_problem(path, value) is None
