"""The SLURM profile (workflow/profiles/slurm) and what it relies on in the rules, without Slurm:
the profile parses as Snakemake reads profiles, names only real options, and every rule that runs
something declares `threads`, `mem_mb` and `runtime` and nothing cluster-specific; with the SLURM
executor plugin (the 'cluster' extra, which CI installs: .ci/run), a dry run through the profile plans
the local run's jobs. The proof against a real Slurm is scripts/slurm_proof.sh (docs/cluster.md).
"""

from __future__ import annotations

import importlib
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[2]
PROFILE = REPO / "workflow" / "profiles" / "slurm" / "config.yaml"
TINY = REPO / "tests" / "workflow" / "config" / "tiny.yaml"
REQUIRE_CLUSTER = "SALTATION_REQUIRE_CLUSTER"


def test_profile_is_yaml_for_the_slurm_executor():
    profile = yaml.safe_load(PROFILE.read_text())
    assert profile["executor"] == "slurm"
    assert isinstance(profile["jobs"], int) and profile["jobs"] >= 1
    assert profile["latency-wait"] >= 5
    assert profile["rerun-incomplete"] is True
    resources = profile["default-resources"]
    assert {"mem_mb", "runtime"} <= set(resources)
    # The account and partition are placeholders for the user to fill in, not values that would
    # be sent to somebody else's cluster.
    assert not any(k in resources for k in ("slurm_account", "slurm_partition"))
    text = PROFILE.read_text()
    assert re.search(r"#\s*slurm_account:", text) and re.search(r"#\s*slurm_partition:", text)


def test_profile_parses_like_snakemake_reads_it():
    from snakemake.profiles import ProfileConfigFileParser

    with open(PROFILE) as fh:
        parsed = ProfileConfigFileParser().parse(fh)
    assert parsed["executor"] == "slurm"
    assert "mem_mb=1000" in parsed["default-resources"]


def test_profile_names_only_real_snakemake_options():
    from snakemake.cli import get_argument_parser

    options = {s[2:] for action in get_argument_parser()._actions for s in action.option_strings if s.startswith("--")}
    profile = yaml.safe_load(PROFILE.read_text())
    # slurm-* options exist only with the plugin installed (the 'cluster' extra)
    unknown = [k for k in profile if k not in options and not k.startswith("slurm-")]
    assert not unknown, f"not Snakemake options: {unknown}"


# Rules as Snakemake itself parses them (threads and resources as declared, before any default or
# profile is applied). In a subprocess: loading a workflow changes the working directory.
_PROBE = """
import json, sys
from pathlib import Path
from snakemake.api import SnakemakeApi
from snakemake.settings.types import ConfigSettings, OutputSettings, ResourceSettings
repo, tiny = Path(sys.argv[1]), Path(sys.argv[2])
with SnakemakeApi(OutputSettings(quiet={"all"})) as api:
    wf = api.workflow(snakefile=repo / "Snakefile", workdir=repo, resource_settings=ResourceSettings(),
                      config_settings=ConfigSettings(configfiles=[tiny]))
    rules = []
    for rule in wf._workflow.rules:
        info = rule.ruleinfo
        declared = dict(info.resources[1]) if info.resources else {}
        rules.append({"name": rule.name, "norun": bool(rule.norun), "threads": info.threads,
                      "resources": sorted(declared)})
print("RULES" + json.dumps(rules))
"""


@pytest.fixture(scope="module")
def rules():
    env = dict(os.environ, NUMBA_NUM_THREADS="1")
    proc = subprocess.run(
        [sys.executable, "-c", _PROBE, str(REPO), str(TINY)],
        capture_output=True,
        text=True,
        timeout=300,
        env=env,
        cwd=REPO,
    )
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    line = next(l for l in proc.stdout.splitlines() if l.startswith("RULES"))
    return json.loads(line[len("RULES") :])


@pytest.mark.workflow
def test_every_rule_declares_threads_mem_and_runtime(rules):
    running = [r for r in rules if not r["norun"]]
    assert {"simulate", "compile_engine", "claims"} <= {r["name"] for r in running}
    missing = {
        r["name"]: [
            k
            for k in ("threads", "mem_mb", "runtime")
            if (r["threads"] is None if k == "threads" else k not in r["resources"])
        ]
        for r in running
    }
    assert not {k: v for k, v in missing.items() if v}, f"rules lacking declarations: {missing}"


@pytest.mark.workflow
def test_no_rule_declares_cluster_settings(rules):
    cluster_specific = {
        r["name"]: [
            k
            for k in r["resources"]
            if k.startswith("slurm") or k in ("partition", "account", "qos", "constraint", "clusters")
        ]
        for r in rules
    }
    assert not {k: v for k, v in cluster_specific.items() if v}


def slurm_plugin():
    """The SLURM executor plugin, or a skip where it is not installed; where the 'cluster' extra is
    required (.ci/run installs it and sets SALTATION_REQUIRE_CLUSTER=1) a missing plugin fails instead,
    so that CI cannot skip the test. (Not CI=1: Hypothesis would switch to its derandomized CI profile.)"""
    if os.environ.get(REQUIRE_CLUSTER) == "1":
        return importlib.import_module("snakemake_executor_plugin_slurm")
    return pytest.importorskip("snakemake_executor_plugin_slurm", reason="the 'cluster' extra is not installed")


def _job_stats(text: str) -> dict[str, int]:
    table = text.split("Job stats:", 1)[1].split("Reasons:", 1)[0]
    return {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\w+)\s+(\d+)$", table, re.M)}


@pytest.mark.workflow
def test_dry_run_through_the_profile_plans_the_same_jobs(tmp_path):
    """With the plugin installed (the 'cluster' extra), a dry run through the profile plans exactly
    the jobs of a local dry run: the profile changes where jobs run, not which."""
    slurm_plugin()
    shutil.copy(REPO / "Snakefile", tmp_path)
    shutil.copy(REPO / "config.yaml", tmp_path)
    shutil.copytree(REPO / "workflow", tmp_path / "workflow", ignore=shutil.ignore_patterns("__pycache__"))
    stats = {}
    for name, extra in (
        ("slurm", ["--workflow-profile", "workflow/profiles/slurm"]),
        ("local", ["--workflow-profile", "none", "-j2"]),
    ):
        proc = subprocess.run(
            [sys.executable, "-m", "snakemake", "-n", "--quiet", "rules", "reason", "--configfile", str(TINY), *extra],
            capture_output=True,
            text=True,
            timeout=300,
            cwd=tmp_path,
        )
        out = proc.stdout + proc.stderr
        assert proc.returncode == 0, out[-4000:]
        stats[name] = _job_stats(out)
    assert stats["slurm"] == stats["local"]
    tiny = yaml.safe_load(TINY.read_text())
    assert stats["slurm"]["simulate"] >= 3 * len(tiny["sweep"]["shields"]) * tiny["sweep"]["seeds"]


def test_without_the_plugin_the_dry_run_test_skips_but_under_ci_fails(monkeypatch):
    # arrange: the plugin cannot be imported
    monkeypatch.setitem(sys.modules, "snakemake_executor_plugin_slurm", None)
    monkeypatch.delenv(REQUIRE_CLUSTER, raising=False)
    # act and assert: a developer's checkout without the extra skips ...
    with pytest.raises(pytest.skip.Exception):
        slurm_plugin()
    # ... and CI, which installs the extra, fails
    monkeypatch.setenv(REQUIRE_CLUSTER, "1")
    with pytest.raises(ImportError):
        slurm_plugin()
