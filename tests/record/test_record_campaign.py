"""record_campaign: every episode's path over its world, coloured by outcome (Figs. 5, 8);
and the rule that only the recorder imports rerun."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import rerun as rr
from record_drive import drive, lab_world

from bulletnav.core.world.model import Task, World
from bulletnav.record.campaign import OUTCOME_COLORS
from bulletnav.record.episode import CampaignEpisode, record_campaign


def _rgba(c) -> int:
    return (c[0] << 24) | (c[1] << 16) | (c[2] << 8) | c[3]


def _static(path: Path) -> dict[str, dict]:
    """Entity -> {component: value} of the static chunks."""
    out: dict[str, dict] = {}
    for chunk in rr.chunk.RrdReader(path).store().stream():
        if chunk.is_static:
            batch = chunk.to_record_batch()
            row = out.setdefault(chunk.entity_path.lstrip("/"), {})
            row.update({n: batch.column(n).to_pylist()[-1] for n in batch.schema.names
                        if not n.startswith("rerun.")})
    return out


@pytest.fixture(scope="module")
def campaign(tmp_path_factory):
    lab = lab_world()
    other = World(name="rec-empty", arena=(4.0, 3.0), tasks=(Task((0.5, 0.5, 0.0), (3.5, 2.5)),))
    runs = [drive(lab, 0, 30), drive(lab, 1, 20)]
    eps = [CampaignEpisode(k, outcome, [(s.true_pose.x, s.true_pose.y) for s in runs[k]])
           for k, outcome in enumerate(("collision", "success"))]
    straight = CampaignEpisode(0, "failure", np.linspace((0.5, 0.5), (2.0, 1.5), 10))
    path = record_campaign(tmp_path_factory.mktemp("camp") / "campaign.rrd",
                           [(lab, eps), (other, [straight])])
    return path, runs, straight


def test_paths_coloured_by_outcome(campaign):
    path, runs, straight = campaign
    ents = _static(path)
    run0 = ents["campaign/rec-lab/runs/task00"]
    assert run0["LineStrips3D:colors"] == [_rgba(OUTCOME_COLORS["collision"])]
    pts = np.array(run0["LineStrips3D:strips"][0])
    want = [lab_world().tasks[0].start[:2]] + [(r.true_pose.x, r.true_pose.y) for r in runs[0]]
    assert np.allclose(pts[:, :2], want, atol=1e-5)
    assert ents["campaign/rec-lab/runs/task01"]["LineStrips3D:colors"] == [_rgba(OUTCOME_COLORS["success"])]
    assert ents["campaign/rec-empty/runs/task00"]["LineStrips3D:colors"] == [_rgba(OUTCOME_COLORS["failure"])]
    # T marks where a run that did not succeed ended; a success has none
    assert "campaign/rec-lab/runs/task00/end" in ents
    assert "campaign/rec-lab/runs/task01/end" not in ents


def test_worlds_tasks_and_summary(campaign):
    path, _, _ = campaign
    ents = _static(path)
    for name in ("campaign/rec-lab/objects/boxes", "campaign/rec-lab/objects/cylinders",
                 "campaign/rec-lab/walls", "campaign/rec-lab/tasks/task01", "campaign/rec-empty/floor/outline"):
        assert name in ents, name
    assert "campaign/rec-empty/objects/boxes" not in ents  # that world has none
    [summary] = ents["summary"]["TextDocument:text"]
    assert "| rec-lab | 2 | 1 | 1 | 0 |" in summary and "| all | 3 | 1 | 1 | 1 |" in summary
    assert len(rr.chunk.RrdReader(path).blueprints()) == 1


def test_campaign_bad_input(tmp_path):
    lab = lab_world()
    with pytest.raises(ValueError, match="appears twice"):
        record_campaign(tmp_path / "c.rrd", [(lab, []), (lab, [])])
    with pytest.raises(ValueError, match="no task 7"):
        record_campaign(tmp_path / "c.rrd", [(lab, [CampaignEpisode(7, "success", np.zeros((2, 2)))])])
    assert list(tmp_path.iterdir()) == []
