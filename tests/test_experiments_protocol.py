"""The SPEC §6.2 protocol on tiny hand-made record files, with counts worked out by hand.

``tests/data/tiny_knife.csv`` (test size 2) is four training records of the knife —
use, use, pass, use — then the test records grasp and use.

Eq. 2 by hand (α = 0.1, initial 0.1, w_i = 1/(i+1) with i = 1 the most recent feedback):

=====  ==========  =========================================================  ========
step   accepted    p(use)                                                     p(pass)
=====  ==========  =========================================================  ========
1      use         0.9·0.1 + 0.1·1 = 0.19                                     0.09
2      use         0.9·0.19 + 0.1·1 = 0.271                                   0.081
3      pass        0.9·0.271 + 0.1·(1/3+1/4)/(13/12) = 0.297746               0.119054
4      use         0.9·0.297746 + 0.1·(1/2+1/4+1/5)/(77/60) = 0.342      0.133122
=====  ==========  =========================================================  ========

grasp, place and push were never accepted: 0.1·0.9⁴ = 0.06561 each.

The OA numbers used below are the stock rule base's (``logic/oa.pl``): grasp holdingPart
0.95, push holdingPart 0.3, cutWith cuttingPart 0.95, grasp cuttingPart 0.3, push
cuttingPart 0.1; every fusion rule's interval is [0.8, 1], so the paper's E3 (the point
policy) orders like Bel = 0.8 · p(task) · Π p(action) (parts and object at confidence 1).
The yielding policy is re-derived from its formulas in
``test_e3_yielding_counts_after_training``, the default (the frequencies policy) in
``test_e3_frequencies_counts_after_training``.
"""
from collections import Counter
from pathlib import Path

import pytest

from intent.errors import IntentError
from intent.harness.experiments.methods import (ActionOnly, Frequency, Fused, Oracle, RandomOrder,
                                        TaskOnly)
from intent.harness.experiments.protocol import (SubjectData, evaluate, expected,
                                                  expected_interactions, learn)
from intent.harness.experiments.records import read_records

DATA = Path(__file__).parent / "data"
KNIFE = ("knife",)


@pytest.fixture(scope="module")
def kb():
    from intent.harness.experiments.knowledge import KnowledgeBase
    return KnowledgeBase()


def eq2(order="recent-first"):
    from intent.habits import Eq2Learner
    return Eq2Learner(alpha=0.1, initial=0.1, order=order)


@pytest.fixture(scope="module")
def tiny(kb):
    stream = [SubjectData("tiny", read_records(DATA / "tiny_knife.csv"))]
    return learn(kb, stream, eq2(), test_size=2)[0].groups[KNIFE]


def counts(method, kb, run, step=None, rounds=60):
    """The set of counts each test record got over many rounds, record by record."""
    values = evaluate(method, kb, run, step, rounds=rounds, seed=3)
    n = len(run.test)
    return [set(values[k::n]) for k in range(n)]


def test_learned_states_follow_eq2_by_hand(tiny):
    assert [r.task for r in tiny.train] == ["use", "use", "pass", "use"]
    assert [r.task for r in tiny.test] == ["grasp", "use"]
    assert len(tiny.states) == 5
    assert set(tiny.states[0].habits.values()) == {0.1}          # the paper's initial p
    p = tiny.states[4].habits
    assert p["use"] == pytest.approx(0.342, abs=1e-4)
    assert p["pass"] == pytest.approx(0.133122, abs=1e-5)
    for task in ("grasp", "place", "push"):
        assert p[task] == pytest.approx(0.06561)
    assert tiny.states[4].counts == {"use": 3, "pass": 1}
    assert tiny.states[4].feedbacks == 4


def test_e2_counts_after_training(kb, tiny):
    # use first, pass second, grasp/place/push tie at 0.06561: grasp is 3rd, 4th or 5th.
    assert counts(TaskOnly(), kb, tiny) == [{3, 4, 5}, {1}]


def test_e2_before_training_is_a_uniform_draw(kb, tiny):
    # all five tasks at 0.1: every position 1..5 is possible for both records.
    assert counts(TaskOnly(), kb, tiny, step=0) == [{1, 2, 3, 4, 5}] * 2


def test_e2_after_one_step(kb, tiny):
    # after "use": use 0.19, the other four tie at 0.09.
    assert counts(TaskOnly(), kb, tiny, step=1) == [{2, 3, 4, 5}, {1}]


def test_e3_counts_after_training(kb, tiny):
    # Bel/0.8: use 0.342·0.95·0.95 = 0.309, grasp = place 0.06561·0.95 = 0.0623,
    # pass 0.1331·0.3 = 0.0399, push 0.06561·0.3 = 0.0197: grasp is 2nd or 3rd.
    assert counts(Fused("point"), kb, tiny) == [{2, 3}, {1}]


def test_the_states_carry_the_accepted_part_actions(tiny):
    state = tiny.states[4]                       # after use, use, pass, use
    assert state.actions == {("knife", "holdingPart", "grasp"): (3, 0),
                             ("knife", "cuttingPart", "cutWith"): (3, 0),
                             ("knife", "cuttingPart", "grasp"): (1, 0)}
    assert tiny.states[0].actions == {}


def test_e3_yielding_counts_after_training(kb, tiny):
    """After 4 feedbacks the rule base's reliability is ρ = 10/14 (κ = 10); each OT prior
    and OA marginal p, discounted by ρ and combined by Dempster's rule with the k
    acceptances of that task or part-action (strength s = 2), has
    Pl = 1 − ρ(1 − p)·(s/(k + s)) / (1 − ρ(1 − p)·k/(k + s)); a candidate's contour is its
    habit times those Pl."""
    know = kb.group(KNIFE)
    rho, s = 10 / 14, 2.0

    def pl(p, k):
        return 1 - rho * (1 - p) * (s / (k + s)) / (1 - rho * (1 - p) * k / (k + s))

    habits = tiny.states[4].habits
    oa = know.marginals(None).actions
    accepted = {("knife", "holdingPart", "grasp"): 3, ("knife", "cuttingPart", "cutWith"): 3,
                ("knife", "cuttingPart", "grasp"): 1}
    contour = {}
    for inst in know.instances:
        value = habits[inst.task] * pl(know.priors[inst.task],
                                       tiny.states[4].counts.get(inst.task, 0))
        for atom in inst.actions:
            value *= pl(oa[atom], accepted.get(atom, 0))
        contour[inst.task] = value
    order = sorted(contour, key=lambda t: -contour[t])
    # use, then pass (its blade grasp confirmed once), then grasp and place tied, push last
    assert order[:2] == ["use", "pass"] and order[-1] == "push"
    assert contour["grasp"] == pytest.approx(contour["place"])
    assert counts(Fused("yielding"), kb, tiny) == [{3, 4}, {1}]


def test_e3_frequencies_counts_after_training(kb, tiny):
    """The default policy after the same 4 feedbacks: the user's frequencies u (changepoint
    detection over the answers, H = 0.001, the class priors' mean worth s = 10 answers;
    re-derived by brute force over every set of change points), the Eq. 2 habit p at
    reliability r = 0.3 (Pl = 1 − r(1 − p)), each OA marginal at ρ_c = 30/(30 + n̄) ⊕ its
    acceptances as above; a candidate's contour is the product."""
    from test_frequencies import brute_force
    know = kb.group(KNIFE)
    state = tiny.states[4]
    answers = [(KNIFE, t) for t in ("use", "use", "pass", "use")]
    u, current = brute_force(answers, 0.001, 10.0, {KNIFE: know.priors})
    assert state.frequencies == pytest.approx(u[KNIFE], abs=1e-9)
    assert state.current == pytest.approx(current[KNIFE], abs=1e-9)
    rho, s = 30 / (30 + current[KNIFE]), 2.0

    def pl(p, k):
        return 1 - rho * (1 - p) * (s / (k + s)) / (1 - rho * (1 - p) * k / (k + s))

    oa = know.marginals(None).actions
    accepted = {("knife", "holdingPart", "grasp"): 3, ("knife", "cuttingPart", "cutWith"): 3,
                ("knife", "cuttingPart", "grasp"): 1}
    contour = {}
    for inst in know.instances:
        value = u[KNIFE][inst.task] * (1 - 0.3 * (1 - state.habits[inst.task]))
        for atom in inst.actions:
            value *= pl(oa[atom], accepted.get(atom, 0))
        contour[inst.task] = value
    order = sorted(contour, key=lambda t: -contour[t])
    scores = Fused().scores(know, state)                     # the default policy
    rule = {know.instance_of[t].rule: t for t in know.tasks}
    assert sorted(scores, key=lambda r: -scores[r]) == [know.instance_of[t].rule for t in order]
    # u: use .444, pass .225, grasp = place .128, push .077 (n̄ = 3.995, ρ_c = 0.883); the
    # blade grasp of pass, confirmed once, keeps Pl 0.48 and holds pass behind grasp and
    # place (0.090 each against 0.080): use, grasp and place tied, pass, push
    assert order[0] == "use" and order[3:] == ["pass", "push"]
    assert contour["grasp"] == pytest.approx(contour["place"])
    assert {rule[r] for r in scores} == set(know.tasks)
    assert counts(Fused(), kb, tiny) == [{2, 3}, {1}]


def test_e3_shared_discounts_the_habit_by_what_the_rule_base_lost(kb, tiny):
    """The shared policy: the same Pl of the OT prior and OA marginals as the yielding
    policy, the habit's p at reliability 1 − ρ (Pl = 1 − (1 − ρ)(1 − p)); the candidate's
    share of the group's frame meets the [0.8, 1] rule: Bel = 0.8·share, Pl = 1, so its
    direction is d = 2q − 1 with q = 1 / (2 − 0.8·share)."""
    know = kb.group(KNIFE)
    rho, s = 10 / 14, 2.0

    def pl(p, k):
        return 1 - rho * (1 - p) * (s / (k + s)) / (1 - rho * (1 - p) * k / (k + s))

    state = tiny.states[4]
    oa = know.marginals(None).actions
    contour = {}
    for inst in know.instances:
        value = 1 - (1 - rho) * (1 - state.habits[inst.task])
        value *= pl(know.priors[inst.task], state.counts.get(inst.task, 0))
        for atom in inst.actions:
            value *= pl(oa[atom], state.actions.get(atom, (0, 0))[0])
        contour[inst.rule] = value
    total = sum(contour.values())
    expected = {rule: 2 / (2 - 0.8 * c / total) - 1 for rule, c in contour.items()}
    assert Fused("shared").scores(know, state) == pytest.approx(expected)
    # and it differs from the yielding policy's, which takes the habit as a point
    assert Fused("yielding").scores(know, state) != pytest.approx(expected)


def test_e1_counts(kb, tiny):
    # grasp holdingPart 0.95 ties with cutWith cuttingPart 0.95; both targets are 1st or 2nd.
    assert counts(ActionOnly(), kb, tiny) == [{1, 2}, {1, 2}]
    know = kb.group(KNIFE)
    scores = ActionOnly().scores(know, tiny.states[0])
    assert scores[(("placeOn", "knife", "holdingPart"),)] == 0.0    # an E1 target OA lacks
    assert len(scores) == 6


def test_frequency_oracle_random(kb, tiny):
    # counts use 3, pass 1, grasp/place/push 0.
    assert counts(Frequency(), kb, tiny) == [{3, 4, 5}, {1}]
    # no generator: the oracle knows the test records' own frequencies (grasp ½, use ½).
    assert tiny.truth_source == "test records"
    assert counts(Oracle(), kb, tiny) == [{1, 2}, {1, 2}]
    assert counts(RandomOrder(), kb, tiny) == [{1, 2, 3, 4, 5}] * 2


def test_rounds_differ_only_in_tie_breaking(kb, tiny):
    values = evaluate(Frequency(), kb, tiny, rounds=200, seed=0)
    grasp = Counter(values[0::2])
    assert set(grasp) == {3, 4, 5} and min(grasp.values()) > 40     # roughly uniform
    assert evaluate(Frequency(), kb, tiny, rounds=5, seed=0) == \
        evaluate(Frequency(), kb, tiny, rounds=5, seed=0)


def test_the_expected_count_is_the_tests_mean_without_its_noise(kb, tiny):
    # 1 + h + k/2: two higher and three tying with the target -> 1 + 2 + 3/2
    assert expected_interactions({"a": 3, "b": 2, "t": 1, "c": 1, "d": 1, "e": 1}, "t") == 4.5
    assert expected_interactions({"t": 1.0, "x": 1.0 - 1e-13}, "t") == 1.5   # float noise ties
    with pytest.raises(IntentError, match="not among the 2 candidates"):
        expected_interactions({"a": 1, "b": 2}, "t")
    # the oracle's distribution here is the test records' own: grasp 1/2, use 1/2. From the
    # counts above: E2 after training grasp {3, 4, 5} (mean 4) and use 1; at step 0 every
    # task ties (mean 3); after one step grasp {2..5} (3.5) and use 1; the paper's E3 grasp
    # {2, 3} and use 1; the oracle ties grasp and use first (1.5 each).
    assert expected(TaskOnly(), kb, tiny) == pytest.approx(0.5 * 4 + 0.5 * 1)
    assert expected(TaskOnly(), kb, tiny, 0) == pytest.approx(3.0)
    assert expected(TaskOnly(), kb, tiny, 1) == pytest.approx(0.5 * 3.5 + 0.5 * 1)
    assert expected(Fused("point"), kb, tiny) == pytest.approx(0.5 * 2.5 + 0.5 * 1)
    assert expected(Oracle(), kb, tiny) == pytest.approx(1.5)
    # and it is what the test's rounds average to
    values = evaluate(TaskOnly(), kb, tiny, rounds=4000, seed=5)
    assert sum(values) / len(values) == pytest.approx(2.5, abs=0.03)


def test_habit_switching_carries_the_learner_over(kb):
    recs = read_records(DATA / "tiny_knife.csv")
    runs = learn(kb, [SubjectData("a", recs), SubjectData("b", recs)], eq2(), test_size=2)
    first, second = runs[0].groups[KNIFE], runs[1].groups[KNIFE]
    assert second.states[0].habits == first.states[-1].habits
    assert second.states[-1].counts == {"use": 6, "pass": 2}
    assert second.states[-1].habits["use"] > first.states[-1].habits["use"]


def test_interleaved_groups_are_learned_in_step_order(kb):
    recs = read_records(DATA / "handmade_subject.csv")
    run = learn(kb, [SubjectData("hand", recs)], eq2(), test_size=10)[0]
    assert set(run.groups) == {("chair",), ("mug",), ("knife",), ("remote",),
                               ("knife", "table"), ("bottle", "mug")}
    for g in run.groups.values():
        assert len(g.train) == 2 and len(g.test) == 10 and len(g.states) == 3
    knife = run.groups[KNIFE]
    assert [r.task for r in knife.train] == ["use", "use"]
    assert knife.states[2].habits["use"] == pytest.approx(0.271)


def test_a_task_the_group_lacks_names_file_and_line(kb):
    stream = [SubjectData("bad", read_records(DATA / "bad_task.csv"))]
    with pytest.raises(IntentError, match=r"bad_task.csv:3: task 'pourOut' is not a task "
                                          r"of knife"):
        learn(kb, stream, eq2(), test_size=1)


def test_an_unknown_object_names_file_and_line(kb, tmp_path):
    path = tmp_path / "r.csv"
    path.write_text("step,objects,task\n1,knife,use\n2,spatula,use\n3,knife,use\n")
    with pytest.raises(IntentError, match=r"r.csv:3: objects spatula"):
        learn(kb, [SubjectData("r", read_records(path))], eq2(), test_size=1)


def test_e1_for_a_pair_scores_atom_tuples_by_product(kb):
    # knife: the 5 atoms OA affords (the pair's E1 targets are among them; placeOn
    # holdingPart is a single-object target only); table: placeOn and push supportingPart.
    know = kb.group(("knife", "table"))
    e1 = ActionOnly()
    scores = e1.scores(know, None)
    assert len(scores) == 5 * 2
    use, place = e1.target(know, "use"), e1.target(know, "place")
    assert use == (("cutWith", "knife", "cuttingPart"), ("placeOn", "table", "supportingPart"))
    assert place == (("grasp", "knife", "holdingPart"), ("placeOn", "table", "supportingPart"))
    assert scores[use] == pytest.approx(0.95 * 0.95) and scores[place] == scores[use]
    # the two targets tie for the top: each is proposed first or second
    rng = __import__("random").Random(0)
    from intent.harness.experiments.protocol import interactions
    assert {interactions(scores, use, rng) for _ in range(50)} == {1, 2}
