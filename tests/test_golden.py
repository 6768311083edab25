"""Golden marginals: what the stock rule base answers for each of the 13 objects and the
two-object groups of SPEC §4. The expected file changes only through
``tests/golden/regenerate.py --write`` (a deliberate, reviewed act)."""
import json
import math
from pathlib import Path

import pytest

from tests.golden.regenerate import GOLDEN, PAIRS, snapshot

EXPECTED = json.loads(Path(GOLDEN).read_text())


@pytest.fixture(scope="module")
def actual():
    return snapshot()


def test_golden_covers_every_object_and_the_spec_pairs(actual):
    from intent.rulebase import RuleBase
    groups = set(RuleBase.load().objects) | {"+".join(p) for p in PAIRS}
    assert set(EXPECTED) == groups == set(actual)
    assert len(groups) == 15


@pytest.mark.parametrize("group", sorted(EXPECTED))
def test_marginals_match_the_golden_file(actual, group):
    for kind in ("tasks", "actions"):
        want, got = EXPECTED[group][kind], actual[group][kind]
        assert set(got) == set(want), f"{group} {kind}: derivable set changed"
        for key, p in want.items():
            assert math.isclose(got[key], p, rel_tol=0, abs_tol=1e-12), (group, key)
    assert actual[group]["fusion"] == EXPECTED[group]["fusion"]


# SPEC §4, last column: the E1 target of each record (rule-base knowledge, not Python).
E1 = {
    ("chair", "place"): ["placeOn chair supportingPart"],
    ("chair", "push"): ["push chair supportingPart"],
    ("remote", "pass"): ["grasp remote holdingPart"],
    ("remote", "grasp"): ["grasp remote holdingPart"],
    ("remote", "place"): ["placeOn remote holdingPart"],
    ("remote", "push"): ["push remote holdingPart"],
    ("remote", "press"): ["press remote buttonPart"],
    ("mug", "pass"): ["grasp mug containingPart"],
    ("mug", "pourOut"): ["pourWith mug containingPart"],
    ("mug", "grasp"): ["grasp mug holdingPart"],
    ("mug", "place"): ["placeOn mug holdingPart"],
    ("mug", "push"): ["push mug containingPart"],
    ("mug", "pourIn"): ["pourWith mug containingPart"],
    ("mug", "insertIn"): ["insertInTo mug containingPart"],
    ("knife", "pass"): ["grasp knife cuttingPart"],
    ("knife", "use"): ["cutWith knife cuttingPart"],
    ("knife", "grasp"): ["grasp knife holdingPart"],
    ("knife", "place"): ["placeOn knife holdingPart"],
    ("knife", "push"): ["push knife holdingPart"],
    ("knife+table", "use"): ["cutWith knife cuttingPart", "placeOn table supportingPart"],
    ("knife+table", "place"): ["grasp knife holdingPart", "placeOn table supportingPart"],
    ("bottle+mug", "pourOut"): ["pourWith bottle containingPart", "pourWith mug containingPart"],
    ("bottle+mug", "pourIn"): ["pourWith bottle containingPart", "pourWith mug containingPart"],
    ("bottle+mug", "insertIn"): ["grasp bottle holdingPart", "insertInTo mug containingPart"],
}


@pytest.mark.parametrize("group,task", sorted(E1))
def test_e1_targets_are_the_spec_table(actual, group, task):
    assert actual[group]["fusion"][task]["e1"] == E1[(group, task)]


def test_paper_rule_ids_and_probabilities(actual):
    assert actual["hammer"]["fusion"]["use"]["rule"] == "r1"
    assert actual["hammer"]["fusion"]["pass"]["rule"] == "r6"
    assert actual["hammer"]["fusion"]["grasp"]["rule"] == "r12"
    assert actual["knife"]["tasks"]["knife/use"] == pytest.approx(0.9)        # paper
    assert actual["remote"]["tasks"]["remote/press"] == pytest.approx(0.7)    # paper
    assert actual["bottle+mug"]["tasks"]["bottle+mug/pourOut"] == pytest.approx(0.93)
    assert actual["knife"]["actions"]["knife/cuttingPart/cutWith"] == pytest.approx(0.95)
    assert actual["knife"]["actions"]["knife/cuttingPart/grasp"] == pytest.approx(0.3)
    assert actual["knife"]["actions"]["knife/cuttingPart/push"] == pytest.approx(0.1)
