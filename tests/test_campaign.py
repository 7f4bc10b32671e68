"""Monte-Carlo campaign: local process pool and a Dask cluster give the same runs."""

from __future__ import annotations

import numpy as np
import pytest

from codegen.sim.campaign import CampaignConfig, run_campaign, sample_runs, write_outputs
from codegen.spec import DEFAULT_VEHICLE

CFG = CampaignConfig(runs=6, param_spread=0.3, duration=20.0, seed=3)


def test_local_campaign_writes_outputs(default_dir, tmp_path):
    runs = run_campaign(default_dir, CFG, workers=2)
    assert [r.index for r in runs] == list(range(CFG.runs))
    assert all(r.metrics["finite"] and r.metrics["ticks"] == 2001 for r in runs)
    # the sampled plants differ, so do the results
    assert len({round(r.metrics["energy"], 6) for r in runs}) == CFG.runs
    text, unhealthy = write_outputs(runs, CFG, tmp_path, DEFAULT_VEHICLE)
    assert "| rms_last30 |" in text
    for name in ("runs.csv", "summary.md", "campaign.png"):
        assert (tmp_path / name).stat().st_size > 200


def test_sampled_plants_are_physical(default_dir):
    import json
    from codegen.oracle import evaluate
    man = json.loads((default_dir / "manifest.json").read_text())
    names = [p["name"] for p in man["theta"]]
    for run in sample_runs(man, CampaignConfig(runs=50, param_spread=0.9)):
        assert np.linalg.eigvalsh(evaluate("mass_matrix", {"theta": run.theta}, names)["M"]).min() > 0
        assert run.theta[names.index("m")] > 0


def test_dask_cluster_gives_the_same_runs(default_dir):
    distributed = pytest.importorskip("distributed")
    local = run_campaign(default_dir, CFG, workers=1)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  dashboard_address=None) as cluster:
        remote = run_campaign(default_dir, CFG, dask_address=cluster.scheduler_address)
    assert [r.metrics for r in remote] == [r.metrics for r in local]
