"""The SLURM profile without a cluster: its plugin options exist, and it never waits forever.

``tests/test_slurm.py`` runs the profile on a real cluster; these checks need none.
"""

from __future__ import annotations

import dataclasses
import importlib.util

import pytest
import yaml
from conftest import REPO_ROOT, TINY_CONFIG, run_snakemake

PROFILE = REPO_ROOT / "workflow" / "profiles" / "slurm" / "config.yaml"


def _profile() -> dict:
    return yaml.safe_load(PROFILE.read_text())


@pytest.mark.skipif(
    importlib.util.find_spec("snakemake_executor_plugin_slurm") is None,
    reason="snakemake-executor-plugin-slurm is not installed (pip install -e '.[slurm]')",
)
@pytest.mark.slow  # seconds of work, not LAMMPS (the fast tier stays an inner loop)
def test_profile_options_are_options_of_the_installed_plugin():
    """Every ``slurm-*`` key is a setting of this plugin version (a typo would be ignored)."""
    from snakemake_executor_plugin_slurm import ExecutorSettings

    fields = {f.name for f in dataclasses.fields(ExecutorSettings)}
    keys = [k for k in _profile() if k.startswith("slurm-")]
    assert keys
    for key in keys:
        assert key.removeprefix("slurm-").replace("-", "_") in fields, key


def test_profile_polls_with_squeue():
    """sacct never sees a finished job on a cluster without accounting: the profile uses squeue."""
    assert _profile()["slurm-status-command"] == "squeue"


@pytest.mark.slow
def test_command_line_default_resources_replace_the_profile_block(tmp_path):
    """What docs/cluster.md warns about: the profile's default-resources do not survive
    ``--default-resources`` on the command line (so account and partition live in the profile)."""
    profile = tmp_path / "profile"
    profile.mkdir()
    (profile / "config.yaml").write_text(
        yaml.safe_dump({"default-resources": {"mem_mb_per_cpu": 1234, "slurm_partition": "pp"}})
    )
    target = "results/tiny/prepare/nu~0.8/seed~1/meta.json"
    common = [target, "-n", "--cores", "1", "--configfile", str(TINY_CONFIG)]
    alone = run_snakemake(tmp_path, *common, "--profile", str(profile)).stdout
    assert "slurm_partition=pp" in alone and "mem_mb_per_cpu=1234" in alone
    both = run_snakemake(
        tmp_path, *common, "--profile", str(profile), "--default-resources", "runtime=7"
    ).stdout
    assert "slurm_partition" not in both and "mem_mb_per_cpu" not in both
