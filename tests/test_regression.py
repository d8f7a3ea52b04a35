"""The committed baselines still hold, and the comparison would notice if they did not."""
import copy
import json
from pathlib import Path

import pytest

from fidelity.regression import CASES, compare, run_case

BASELINES = Path(__file__).resolve().parents[1] / "results" / "baselines"


@pytest.fixture(scope="module")
def current():
    return {name: run_case(name, deck, manoeuvre, params) for name, deck, manoeuvre, params in CASES}


@pytest.mark.parametrize("name", [c[0] for c in CASES])
def test_matches_committed_baseline(current, name):
    baseline = json.loads((BASELINES / f"{name}.json").read_text())
    assert compare(current[name], baseline) == []


def test_a_changed_metric_or_channel_is_reported(current):
    name = CASES[0][0]
    base = current[name]
    changed = copy.deepcopy(base)
    changed["metrics"]["linkage"]["roll_ss_deg"] *= 1.01
    assert any("linkage.roll_ss_deg" in p for p in compare(changed, base))
    changed = copy.deepcopy(base)
    changed["channels"]["swing_arm"]["yaw_rate"] = [v * 1.05 for v in changed["channels"]["swing_arm"]["yaw_rate"]]
    assert any("swing_arm.yaw_rate" in p for p in compare(changed, base))
