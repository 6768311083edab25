"""The Reasoner keeps the user's frequencies (the default policy's evidence): in memory, or
rebuilt from a profile's history, which keeps every answer in the order it was given."""
from intent.frequencies import UserFrequencies
from intent.reasoner import Reasoner

KNIFE = {"objects": [{"name": "knife", "confidence": 0.97}]}
MUG = {"objects": [{"name": "mug", "confidence": 0.95}]}
ANSWERS = [(KNIFE, "use"), (MUG, "pourOut"), (KNIFE, "use"), (MUG, "pass"), (KNIFE, "place"),
           (MUG, "place"), (KNIFE, "place"), (KNIFE, "pass")]


def answer(reasoner, answers=ANSWERS):
    for scene, task in answers:
        reasoner.feedback(scene, task)


def test_in_memory_the_frequencies_follow_every_answer():
    reasoner = Reasoner(seed=0)
    answer(reasoner)
    model = UserFrequencies()
    for scene, task in ANSWERS:
        model.update((scene["objects"][0]["name"],), reasoner.priors(scene), task)
    priors = reasoner.priors(KNIFE)
    user = reasoner.user_evidence(("knife",), priors)
    assert user.frequencies == model.frequencies(("knife",), priors)
    assert user.current == model.current(("knife",)) > 0
    top = reasoner.rank(KNIFE)[0]
    assert top["task"] in ("place", "use")


def test_a_profile_reopened_ranks_as_the_reasoner_that_learned_it(tmp_path):
    path = tmp_path / "me.json"
    answer(Reasoner(profile=path, seed=0))
    live = Reasoner(seed=0)
    answer(live)
    reopened = Reasoner(profile=path, seed=0)
    for scene in (KNIFE, MUG):
        assert reopened.rank(scene) == live.rank(scene)
    priors = live.priors(KNIFE)
    assert reopened.user_evidence(("knife",), priors) == live.user_evidence(("knife",), priors)


def test_another_writers_answers_reach_the_frequencies(tmp_path):
    """Two Reasoners on one profile: each writer's record re-reads the other's answers (the
    profile's revision check), and the frequencies are rebuilt from the merged history in
    its order, like the habits; a Reasoner sees the other's answers from its next record."""
    path = tmp_path / "me.json"
    first, second = Reasoner(profile=path, seed=0), Reasoner(profile=path, seed=0)
    answer(first, ANSWERS[:4])
    priors = first.priors(KNIFE)
    assert second.user_evidence(("knife",), priors).current == 0.0   # read before them
    answer(second, ANSWERS[4:])                  # re-reads first's four, adds its four
    answer(first, [(KNIFE, "place")])            # re-reads second's four, adds one
    lived = ANSWERS + [(KNIFE, "place")]
    for reasoner, seen in ((first, lived), (second, lived[:8])):
        expected = UserFrequencies()
        for scene, task in seen:
            expected.update((scene["objects"][0]["name"],), first.priors(scene), task)
        user = reasoner.user_evidence(("knife",), priors)
        assert user.frequencies == expected.frequencies(("knife",), priors)
        assert user.current == expected.current(("knife",))


def test_a_change_shown_on_the_mug_lowers_the_knifes_current_evidence():
    reasoner = Reasoner(seed=0)
    answer(reasoner, [(KNIFE, "use"), (MUG, "pourOut")] * 20)
    priors = reasoner.priors(KNIFE)
    stable = reasoner.user_evidence(("knife",), priors).current
    answer(reasoner, [(MUG, "place")] * 8)
    assert reasoner.user_evidence(("knife",), priors).current < 0.5 * stable
    # the knife's habit (Eq. 2) has not moved, the frequencies have
    assert reasoner.rank(KNIFE)[0]["task"] == "use"
