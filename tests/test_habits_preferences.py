"""Learned action preferences (intent.preferences) and how the Reasoner feeds them.

A yes to a sequence counts one acceptance for each of its part-actions, on the group and as
the way of its task; a refused candidate of the same task counts a refusal of that task's
way for the part-actions the accepted one does not use; a refused candidate of another task
counts nothing. Counted by hand below.
"""
import json

import pytest

from intent.errors import IntentError
from intent.habits import Eq2Learner, Learner
from intent.preferences import ActionPreferences

HOLD = ("knife", "holdingPart", "grasp")
CUT = ("knife", "cuttingPart", "cutWith")
BLADE = ("knife", "cuttingPart", "grasp")
PUSH = ("knife", "holdingPart", "push")


def test_acceptances_and_same_task_refusals_are_counted():
    prefs = ActionPreferences()
    prefs.update("knife", "use", [HOLD, CUT])
    prefs.update("knife", "pass", [HOLD], refused=[[BLADE], [HOLD]])  # handle after blade
    prefs.update(("knife",), "pass", [BLADE, BLADE])          # a repeated atom counts once
    assert prefs.counts("knife") == {HOLD: (2, 0), CUT: (1, 0), BLADE: (1, 0)}
    assert prefs.ways("knife") == {"use": {HOLD: (1, 0), CUT: (1, 0)},
                                   "pass": {HOLD: (1, 0), BLADE: (1, 1)}}
    assert prefs.counts("mug") == {} and prefs.ways("mug") == {}
    assert prefs.groups() == (("knife",),)


def test_a_bad_part_action_or_task_changes_nothing():
    prefs = ActionPreferences()
    prefs.update("knife", "grasp", [HOLD])
    with pytest.raises(IntentError, match="part-action must be"):
        prefs.update("knife", "use", [CUT, ("knife", "cuttingPart")])
    with pytest.raises(IntentError, match="part-action must be"):
        prefs.update("knife", "use", [CUT], refused=[[("knife", "", "grasp")]])
    with pytest.raises(IntentError, match="task must be a name"):
        prefs.update("knife", "", [CUT])
    with pytest.raises(IntentError, match=r"grasp\(mug, holdingPart\) is not of group knife"):
        prefs.update("knife", "use", [CUT], refused=[[("mug", "holdingPart", "grasp")]])
    assert prefs.counts("knife") == {HOLD: (1, 0)}
    assert prefs.ways("knife") == {"grasp": {HOLD: (1, 0)}}


def test_round_trip_through_json():
    prefs = ActionPreferences()
    prefs.update("knife", "use", [HOLD, CUT])
    prefs.update(("bottle", "mug"), "pourOut", [("bottle", "holdingPart", "grasp")],
                 refused=[[("bottle", "containingPart", "grasp")]])
    text = json.dumps(prefs.to_dict())
    again = ActionPreferences.from_dict(json.loads(text))
    assert again == prefs and again.counts("bottle+mug") == prefs.counts(("bottle", "mug"))
    assert again.ways("bottle+mug") == prefs.ways(("bottle", "mug"))
    assert again.copy() == prefs and again.copy() is not again
    # the answers each task's ways were counted from are not written: a profile's history
    # holds them (count_answers); a copy keeps them
    assert prefs.answers("bottle+mug") == {"pourOut": 1} and prefs.copy().answers(
        ("bottle", "mug")) == {"pourOut": 1}
    assert again.answers("bottle+mug") == {}
    # a way's entry names its task; the group's entries come first
    assert json.loads(text)["bottle+mug"][-1] == {
        "task": "pourOut", "object": "bottle", "part": "containingPart", "action": "grasp",
        "accepted": 0, "refused": 1}


def test_a_version_2_entry_list_is_the_groups_counts_and_has_no_ways():
    entries = {"knife": [{"object": "knife", "part": "holdingPart", "action": "grasp",
                          "accepted": 3, "refused": 2}]}
    old = ActionPreferences.from_dict(entries, version=2)
    assert old.counts("knife") == {HOLD: (3, 2)} and old.ways("knife") == {}
    history = [{"group": "knife", "task": "use", "actions": [list(HOLD), list(CUT)]},
               {"group": "knife", "task": "pass"},                    # a task name only
               {"group": "knife", "task": "use", "actions": [list(HOLD), list(CUT)]}]
    assert old.count_ways(history).ways("knife") == {"use": {HOLD: (2, 0), CUT: (2, 0)}}
    assert old.counts("knife") == {HOLD: (3, 2)}                 # the group's as they were
    assert old.answers("knife") == {"use": 2}                     # the pass named no way
    assert old.count_answers(history[:1]).answers("knife") == {"use": 1}   # recounted
    # a refusal the history explains (an answer that named a sequence without the
    # part-action: the ranking counts it as the way's) leaves the group's counts
    passes = [{"group": "knife", "task": "pass", "actions": [list(BLADE)]}] * 3
    again = ActionPreferences.from_dict(entries, version=2).count_ways(history + passes)
    assert again.counts("knife") == {HOLD: (3, 0)}
    assert again.ways("knife")["pass"] == {BLADE: (3, 0)}
    one = ActionPreferences.from_dict(entries, version=2).count_ways(history + passes[:1])
    assert one.counts("knife") == {HOLD: (3, 1)}                 # one of the two explained
    with pytest.raises(IntentError, match=r"knife\[0\]\.task: not a field of a version-2"):
        ActionPreferences.from_dict({"knife": [{"task": "use", **entries["knife"][0]}]},
                                    version=2)


@pytest.mark.parametrize("data, message", [
    ([], "preferences: expected an object"),
    ({"": []}, "'' is not an object group"),
    ({"knife": "grasp"}, r"preferences\.knife: expected a list"),
    ({"knife": [3]}, r"preferences\.knife\[0\]: expected an object"),
    ({"knife": [{"object": "knife", "part": "holdingPart", "action": 7, "accepted": 1,
                 "refused": 0}]}, r"preferences\.knife\[0\]\.action: expected a name"),
    ({"knife": [{"object": "knife", "part": "holdingPart", "action": "grasp",
                 "accepted": 1.5, "refused": 0}]}, r"\[0\]\.accepted: expected a count"),
    ({"knife": [{"task": 3, "object": "knife", "part": "holdingPart", "action": "grasp",
                 "accepted": 1, "refused": 0}]},
     r"preferences\.knife\[0\]\.task: expected a name"),
    ({"knife": [{"task": "use", "object": "knife", "part": "holdingPart", "action": "grasp",
                 "accepted": 1, "refused": 0}] * 2},
     r"preferences\.knife\[1\]: grasp\(knife, holdingPart\) for use listed twice"),
])
def test_bad_fields_are_named(data, message):
    with pytest.raises(IntentError, match=message):
        ActionPreferences.from_dict(data)


def test_learners_count_acceptances_and_keep_them_through_serialisation():
    learner = Eq2Learner()
    priors = {"use": 0.9, "pass": 0.6, "grasp": 0.5}
    for task in ("use", "pass", "use"):
        learner.update("knife", priors, task)
    assert learner.acceptances("knife") == {"use": 2, "pass": 1}
    assert learner.acceptances("mug") == {}
    assert Learner.from_dict(learner.to_dict()).acceptances("knife") == {"use": 2, "pass": 1}


def test_the_reasoner_learns_the_accepted_sequence_in_memory():
    from intent.reasoner import Reasoner
    reasoner = Reasoner(seed=0)
    scene = {"objects": [{"name": "knife", "confidence": 0.97}]}
    best = {c["task"]: c for c in reasoner.rank(scene)}
    report = reasoner.feedback(scene, best["use"], refused=[best["pass"], best["grasp"]])
    # the refused candidates are of other tasks: they teach no part-action anything
    assert report["actions"] == [list(HOLD), list(CUT)]
    assert reasoner.preferences.counts("knife") == {HOLD: (1, 0), CUT: (1, 0)}
    reasoner.feedback(scene, "pass")                          # a task name: its one sequence
    assert reasoner.preferences.counts("knife")[BLADE] == (1, 0)
    user = reasoner.user_evidence(("knife",))
    assert user.feedbacks == 2 and user.tasks == {"use": 1, "pass": 1}


def test_a_candidate_of_another_rule_base_teaches_the_habit_only():
    from intent.reasoner import Reasoner
    reasoner = Reasoner(seed=0)
    scene = {"objects": [{"name": "knife", "confidence": 0.97}]}
    report = reasoner.feedback(scene, {"task": "use", "rule": "r999", "objects": ["knife"]})
    assert report["actions"] == [] and reasoner.preferences.counts("knife") == {}
    assert reasoner.learner.acceptances("knife") == {"use": 1}


def test_the_default_policy_gives_way_to_what_the_user_accepts():
    """A new user's knife: the affordances put pass (grasp the blade, 0.3) last but one;
    after a user who hands the knife over 12 times in 15, pass leads."""
    from intent.reasoner import Reasoner
    reasoner = Reasoner(seed=0)
    scene = {"objects": [{"name": "knife", "confidence": 1.0}]}
    first = [c["task"] for c in reasoner.rank(scene)]
    assert first.index("pass") >= 3
    for k in range(15):
        reasoner.feedback(scene, "pass" if k % 5 else "use")
    assert reasoner.rank(scene)[0]["task"] == "pass"
    point = Reasoner(seed=0, policy="point")
    for k in range(15):
        point.feedback(scene, "pass" if k % 5 else "use")
    assert point.rank(scene)[0]["task"] == "pass"           # Eq. 2 alone gets there too,
    assert point.rank(scene)[0]["bel"] < reasoner.rank(scene)[0]["bel"]  # less sure


# A second way to pass a knife, added to a copy of the rule base by a rule file edit only
# (the stock rule base has one sequence per task, SPEC §4, which `intent lint` checks).
PASS_BY_HANDLE = """
% r90: pass a knife-like tool by its handle, the blade toward the user.
fusion(r90, pass, [O],
       [part(O, holdingPart)],
       [act(O, holdingPart, grasp)],
       [step(grasp, O, holdingPart, none), step(handOver, O, none, none)],
       [0.8, 1.0],
       [e1(grasp, O, holdingPart)]) :-
    has_part(O, holdingPart), has_part(O, cuttingPart).
"""
KNIFE_SCENE = {"objects": [{"name": "knife", "confidence": 1.0}]}


@pytest.fixture
def two_ways_to_pass(tmp_path, logic_dir):
    import shutil
    copy = tmp_path / "logic"
    shutil.copytree(logic_dir, copy)
    with open(copy / "fusion.pl", "a", encoding="utf-8") as f:
        f.write(PASS_BY_HANDLE)
    return copy


def passes(reasoner):
    return [c["rule"] for c in reasoner.rank(KNIFE_SCENE) if c["task"] == "pass"]


def answer_with(reasoner, rule):
    """The user refuses every proposal until ``rule``'s candidate and accepts it."""
    ranked = reasoner.rank(KNIFE_SCENE)
    at = [c["rule"] for c in ranked].index(rule)
    reasoner.feedback(KNIFE_SCENE, ranked[at], refused=ranked[:at])


def handle_over_blade(reasoner, passes_so_far):
    """Whether the handle way of passing should still come first, re-derived from the
    formula of docs/ds.md: the two ways share the task's frequency and habit, so they differ
    in their grasp alone — the OA marginal at reliability ρ_c ⊕ the user's answers about it
    on the knife, and, for the handle, the way's IDM Pl s/(k + s) after k passes that did
    without it."""
    from intent.reasoning.policy import EvidencePolicy, yielded
    policy = EvidencePolicy()
    s = policy.acceptance_strength
    user = reasoner.user_evidence(("knife",), reasoner.priors(KNIFE_SCENE))
    rho = policy.current_reliability(user.current)
    oa = reasoner.engine.compile(reasoner.scene(KNIFE_SCENE)).evaluate({}).actions
    handle = yielded(oa[HOLD], rho, *user.actions.get(HOLD, (0, 0)), s)[1] \
        * s / (passes_so_far + s)
    blade = yielded(oa[BLADE], rho, *user.actions.get(BLADE, (0, 0)), s)[1]
    return handle > blade


def test_the_users_way_of_passing_is_learned_from_the_passes(two_ways_to_pass, tmp_path):
    from intent.reasoner import Reasoner
    reasoner = Reasoner(two_ways_to_pass, profile=tmp_path / "u.json", seed=0)
    # the rule base's order: grasp holdingPart 0.95 before grasp cuttingPart 0.3 (oa.pl)
    assert passes(reasoner) == ["r90", "r7"]
    # a user who takes the knife by the blade: the handle way refused while it comes first
    lead = None
    for k in range(1, 16):
        answer_with(reasoner, "r7")
        if lead is None:
            assert (passes(reasoner)[0] == "r90") == handle_over_blade(reasoner, k), k
            if passes(reasoner)[0] == "r7":
                lead = k
    # one refusal leaves the handle 0.95 · 2/3 against the blade's 0.42; two, 0.48 against 0.51
    assert lead == 2, lead
    counts = reasoner.preferences.counts("knife")
    assert counts[BLADE] == (15, 0) and HOLD not in counts     # never accepted on the knife
    # refused as the way of passing, only while it was proposed first
    assert reasoner.preferences.ways("knife")["pass"] == {BLADE: (15, 0), HOLD: (0, lead)}
    # the profile keeps it: a reopened one scores as the Reasoner that learned it (ties,
    # here place and grasp, are broken at random)
    again = Reasoner(two_ways_to_pass, profile=tmp_path / "u.json", seed=0)
    assert {c["rule"]: c["mu"] for c in again.rank(KNIFE_SCENE)} == \
        {c["rule"]: c["mu"] for c in reasoner.rank(KNIFE_SCENE)}
    assert passes(again) == ["r7", "r90"]
    # the paper's fixed-interval fusion never learns the way: its part-actions stay the
    # rule base's marginals whatever the user refuses
    point = Reasoner(two_ways_to_pass, seed=0, policy="point")
    for _ in range(15):
        answer_with(point, "r7")
    assert passes(point) == ["r90", "r7"]


def test_the_way_learned_does_not_depend_on_which_way_was_proposed_first(two_ways_to_pass):
    """The same answers, the handle way refused before each blade pass or not (as when the
    blade way came first): the same ranking, by the passes' answers alone."""
    from intent.reasoner import Reasoner
    said_no, said_yes = Reasoner(two_ways_to_pass, seed=0), Reasoner(two_ways_to_pass, seed=0)
    for rule in ("r90", "r7", "r90", "r90", "r7", "r90"):
        for reasoner, refuse in ((said_no, True), (said_yes, False)):
            ranked = reasoner.rank(KNIFE_SCENE)
            at = [c["rule"] for c in ranked].index(rule)
            before = [c for c in ranked[:at] if c["task"] == "pass"] if refuse else []
            reasoner.feedback(KNIFE_SCENE, ranked[at], refused=before)
    assert said_no.preferences.ways("knife") != said_yes.preferences.ways("knife")
    assert {c["rule"]: c["mu"] for c in said_no.rank(KNIFE_SCENE)} == pytest.approx(
        {c["rule"]: c["mu"] for c in said_yes.rank(KNIFE_SCENE)})
    assert passes(said_no) == ["r90", "r7"]          # the handle way, 4 passes of 6

    def blade_way(reasoner):
        blade = next(c for c in reasoner.rank_fused(KNIFE_SCENE) if c.instance.rule == "r7")
        return [(e.accepted, e.refused) for e in blade.evidence if e.kind == "way"]

    # a yes naming the task only says nothing about the way: no way is refused by it
    assert blade_way(said_yes) == [(2, 4)]
    said_yes.feedback(KNIFE_SCENE, "pass")
    assert said_yes.learner.acceptances(("knife",))["pass"] == 7
    assert blade_way(said_yes) == [(2, 4)]


def test_lint_reports_a_second_way_unless_asked_to_accept_it(two_ways_to_pass, capsys):
    from intent.harness.cli import main
    fusion = two_ways_to_pass / "fusion.pl"
    assert main(["lint", "--logic", str(two_ways_to_pass), "--no-assets"]) == 1
    out = capsys.readouterr().out.strip().splitlines()
    assert len(out) == 1 and "task(pass, knife) has 2 fusion rules (r7, r90)" in out[0]
    assert "--alternatives" in out[0]
    assert main(["lint", "--logic", str(two_ways_to_pass), "--no-assets",
                 "--alternatives"]) == 0
    assert capsys.readouterr().out.startswith(f"{two_ways_to_pass}: ok")
    # every other check still runs with the flag: an interval above 1 is reported
    fusion.write_text(fusion.read_text().replace(
        PASS_BY_HANDLE, PASS_BY_HANDLE.replace("[0.8, 1.0]", "[0.8, 1.2]")))
    assert main(["lint", "--logic", str(two_ways_to_pass), "--no-assets",
                 "--alternatives"]) == 1
    line = capsys.readouterr().out.strip()
    assert line.startswith("fusion.pl:") and "rule r90: interval [0.8, 1.2]" in line, line
    assert "\n" not in line


def test_why_names_every_way_of_the_task_in_rank_order(two_ways_to_pass):
    from intent.reasoner import Reasoner
    reasoner = Reasoner(two_ways_to_pass, seed=0)
    ranked = reasoner.rank(KNIFE_SCENE)
    ranks = {c["rule"]: k for k, c in enumerate(ranked, start=1) if c["task"] == "pass"}
    answer = reasoner.why(KNIFE_SCENE, "pass")
    assert [(w["rank"], w["rule"]) for w in answer["ways"]] == \
        sorted((k, rule) for rule, k in ranks.items())
    assert (answer["rank"], answer["rule"]) == (ranks["r90"], "r90")   # the best way leads
    assert answer["explain"][0].startswith("r90 ")
    assert answer["message"].endswith(f"its other ways: candidate {ranks['r7']} (rule r7, "
                                      f"[Bel {ranked[ranks['r7'] - 1]['bel']:.3f}, Pl 1.000], "
                                      f"μ {ranked[ranks['r7'] - 1]['mu']:.3f})")
    # the stock rule base: one way, as before
    stock = Reasoner(seed=0).why(KNIFE_SCENE, "pass")
    assert [w["rule"] for w in stock["ways"]] == ["r7"] and "other ways" not in stock["message"]


@pytest.mark.parametrize("cuts_per_pass", [1, 2])
def test_the_users_way_of_passing_is_learned_between_cuts(two_ways_to_pass, cuts_per_pass):
    """Every cut is a yes to grasping the knife by its handle, on the knife and as the way
    of cutting; the refusals of the handle way of passing stay with passing. So the blade way
    leads the passes after as many passes as without the cuts (the test above), and the
    cut, done by the handle, stays first among the uses."""
    from intent.reasoner import Reasoner
    reasoner = Reasoner(two_ways_to_pass, seed=0)
    pattern = ["r7"] + ["r2"] * cuts_per_pass
    passes_at_lead = None
    for k in range(12 * len(pattern)):
        answer_with(reasoner, pattern[k % len(pattern)])
        if passes_at_lead is None and passes(reasoner)[0] == "r7":
            passes_at_lead = k // len(pattern) + 1
    assert passes_at_lead == 2, passes_at_lead
    assert passes(reasoner)[0] == "r7"                    # and keeps leading
    assert reasoner.preferences.counts("knife")[HOLD] == (12 * cuts_per_pass, 0)
    ways = reasoner.preferences.ways("knife")
    assert ways["pass"][HOLD] == (0, passes_at_lead)
    assert ways["use"][HOLD] == (12 * cuts_per_pass, 0)
    assert reasoner.rank(KNIFE_SCENE)[0]["rule"] == "r2"   # the user's most frequent task
