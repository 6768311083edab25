"""The replications' claims judged on sets of 10 seeds (intent.harness.experiments.replications):
per-seed entries built by hand, each claim's verdict re-derived from its wording."""
import pytest

from intent.harness.experiments.replications import SET_SIZE, set_verdicts

LENGTHS = ("5", "15", "50", "full")
EVERY, LIVED, BEST, EARLY, ORACLE = (
    "E3 <= E2 at every length", "E3 lived < E2 lived", "E3 lived < the best other E2 lived",
    "E3 <= 0.90 * E2 after 5", "E3 <= 1.03 * oracle after full training")


def entry(seed, *, e2=2.0, e3=1.7, lived_e3=1.9, lived_e2=2.0, lived_cp=1.95,
          lived_mix=1.99, test_e3=1.8, oracle=1.76, oracle_steps=1.85, lived_oracle=1.8):
    """One seed: E3 and E2 after every length, the lived means, the tests after full training."""
    methods = {"E2": {"test": 1.9, "training": lived_e2},
               "E3": {"test": test_e3, "training": lived_e3},
               "E2[changepoint]": {"test": 1.85, "training": lived_cp},
               "E2[dirichlet-mix]": {"test": 1.9, "training": lived_mix},
               "oracle": {"test": oracle, "training": lived_oracle}}
    steps = {"E2": {length: e2 for length in LENGTHS}, "E3": {length: e3 for length in LENGTHS},
             "oracle": {length: oracle_steps for length in LENGTHS}}
    return {"seed": seed, "single": methods, "steps": {"single": steps}, "expected": {}}


def judged(per_seed):
    return set_verdicts(per_seed, "single", LENGTHS)


def test_every_claim_on_a_set_that_meets_them():
    result = judged([entry(s) for s in range(100, 110)])
    assert result["size"] == SET_SIZE == 10 and result["of"] == 1 and result["all"] == 1
    [one] = result["sets"]
    assert one["seeds"] == [100, 109] and one["best_other"] == "E2[changepoint]"
    assert one["holds"] == {EVERY: True, LIVED: True, BEST: True, EARLY: True, ORACLE: True}


def test_the_sets_are_consecutive_and_a_partial_set_is_not_judged():
    seeds = [entry(s) for s in range(25)]
    result = judged(seeds)
    assert result["of"] == 2 and [s["seeds"] for s in result["sets"]] == [[0, 9], [10, 19]]
    assert judged(seeds[:9]) == {"size": 10, "of": 0, "held": dict.fromkeys(
        (EVERY, LIVED, BEST, EARLY, ORACLE), 0), "all": 0, "sets": []}


def test_the_early_gain_and_the_oracle_bound_are_on_the_sets_means():
    # E3 after 5 is 0.9·E2 on the mean (one seed far above, the rest below): holds on the
    # mean though one seed misses it
    block = [entry(s, e3=1.6) for s in range(9)] + [entry(9, e3=3.6)]
    assert sum(e["steps"]["single"]["E3"]["5"] for e in block) / 10 == pytest.approx(1.8)
    assert judged(block)["sets"][0]["holds"][EARLY] is True
    block[-1] = entry(9, e3=3.61)                     # the mean 1.801 > 0.9 · 2.0
    assert judged(block)["sets"][0]["holds"][EARLY] is False
    # the oracle: E3 1.8 against 1.03 · oracle
    over = [entry(s, oracle=1.8 / 1.031) for s in range(10)]
    assert judged(over)["sets"][0]["holds"][ORACLE] is False
    at = [entry(s, oracle=1.8 / 1.03) for s in range(10)]
    assert judged(at)["sets"][0]["holds"][ORACLE] is True


def test_every_length_is_on_the_means_and_fails_at_any_length():
    block = [entry(s) for s in range(10)]
    block[0]["steps"]["single"]["E3"]["50"] = 4.71          # the mean 2.001 > E2's 2.0
    holds = judged(block)["sets"][0]["holds"]
    assert holds[EVERY] is False and holds[EARLY] is True
    block[0]["steps"]["single"]["E3"]["50"] = 4.7           # the mean 2.0: no more than E2
    assert judged(block)["sets"][0]["holds"][EVERY] is True


def test_the_lived_claims_want_nine_seeds_of_ten_strictly_fewer():
    nine = [entry(s) for s in range(9)] + [entry(9, lived_e3=2.0)]   # a tie is not fewer
    holds = judged(nine)["sets"][0]["holds"]
    assert holds[LIVED] is True and holds[BEST] is True
    eight = nine[:8] + [entry(8, lived_e3=2.0), entry(9, lived_e3=2.0)]
    holds = judged(eight)["sets"][0]["holds"]
    assert holds[LIVED] is False and holds[BEST] is False
    assert judged(eight)["held"][LIVED] == 0 and judged(eight)["all"] == 0


def test_the_best_other_learner_is_the_sets_own():
    # on this set dirichlet-mix lives through fewer than changepoint, and E3 does not beat it
    block = [entry(s, lived_cp=1.95, lived_mix=1.85) for s in range(10)]
    [one] = judged(block)["sets"]
    assert one["best_other"] == "E2[dirichlet-mix]"
    assert one["holds"][LIVED] is True and one["holds"][BEST] is False


def test_the_oracle_in_e3s_place_says_what_the_truth_itself_meets():
    # the truth after 5 steps is 1.85, above 0.9 · E2 = 1.8: no ranking reaches that gain on
    # this set, though E3 (1.7 on these made-up records) does
    block = [entry(s) for s in range(10)]
    oracle = set_verdicts(block, "single", LENGTHS, method="oracle")
    [one] = oracle["sets"]
    assert one["holds"] == {"oracle <= E2 at every length": True,
                            "oracle lived < E2 lived": True,
                            "oracle lived < the best other E2 lived": True,
                            "oracle <= 0.90 * E2 after 5": False,
                            "oracle <= 1.03 * oracle after full training": True}
    assert oracle["all"] == 0 and judged(block)["all"] == 1
    block = [entry(s, oracle_steps=1.8) for s in range(10)]
    assert set_verdicts(block, "single", LENGTHS, method="oracle")["all"] == 1


def test_a_run_of_two_sets_or_more_draws_the_claims_by_set(tmp_path):
    from intent.harness.experiments.figures import claims_figure

    def run(n):
        per_seed = [entry(s) for s in range(n)]
        sets = {m: set_verdicts(per_seed, "single", LENGTHS, method=m) for m in ("E3", "oracle")}
        return {"seeds": list(range(n)), "single": {"fusion": {"sets": sets}},
                "multi": {"fusion": {}}}

    assert claims_figure(run(10), tmp_path) == []           # one set: nothing to count
    [path] = claims_figure(run(20), tmp_path)
    assert path.name == "fig18_claims_by_set.png" and path.stat().st_size > 1000


def test_the_report_counts_the_sets_meeting_each_claim():
    from intent.harness.experiments.report import sets_section
    per_seed = [entry(s) for s in range(20)]
    per_seed[3]["single"]["E3"]["training"] = 2.5     # the first set: E3 lives through more
    per_seed[4]["single"]["E3"]["training"] = 2.5     # than E2 on 2 seeds of 10
    rep = {"single": {"fusion": {"sets": {m: set_verdicts(per_seed, "single", LENGTHS, method=m)
                                          for m in ("E3", "oracle")}}},
           "multi": {"fusion": {}}}
    lines = sets_section(rep)
    assert "| claim | E3, single | oracle, single | E3, multi | oracle, multi |" in lines
    assert "| … lived < E2 lived | 1/2 | 2/2 | – | – |" in lines
    assert "| … <= 0.90 * E2 after 5 | 2/2 | 0/2 | – | – |" in lines
    assert lines[-1] == "| every claim | 1/2 | 0/2 | – | – |"
    rep["single"]["fusion"]["sets"] = {m: set_verdicts(per_seed[:9], "single", LENGTHS, method=m)
                                       for m in ("E3", "oracle")}
    assert sets_section(rep) == []                    # no whole set: no table
