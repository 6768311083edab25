"""``intent experiment``: a hand-written records file runs unchanged; the full run's claims."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

DATA = Path(__file__).parent / "data"
METHODS = ("E1", "E2", "E3", "oracle")


def intent(*args, timeout=300):
    return subprocess.run([sys.executable, "-m", "intent", *map(str, args)],
                          capture_output=True, text=True, timeout=timeout)


def test_handmade_records_run_through_the_ablation(tmp_path):
    out = intent("experiment", "ablation", "--records", DATA / "handmade_subject.csv",
                 "--json", "--out", tmp_path, "--no-progress")
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout)
    assert set(result) == {"single", "multi"}          # SPEC §8's shape
    for kind in ("single", "multi"):
        for m in METHODS:
            entry = result[kind][m]
            assert isinstance(entry["mean"], float) and isinstance(entry["std"], float)
            assert entry["mean"] >= 1.0
        assert result[kind]["oracle"]["source"] == "test records"
    # 4 single-object groups and 2 pairs, 10 test records each, 5 rounds
    assert result["single"]["E1"]["n"] == 4 * 10 * 5
    assert result["multi"]["E1"]["n"] == 2 * 10 * 5
    for png in ("fig11_action_intent.png", "fig12_action_sequence.png", "fig13_ablation.png"):
        assert (tmp_path / png).stat().st_size > 1000
    assert json.loads((tmp_path / "ablation.json").read_text()) == result


def test_records_given_twice_is_habit_switching(tmp_path):
    path = DATA / "handmade_subject.csv"
    out = intent("experiment", "habits", "--records", path, "--records", path, "--json",
                 "--out", tmp_path, "--no-progress")
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout)
    assert result["subjects"] == ["handmade_subject", "handmade_subject#2"]
    knife = result["groups"]["knife"]
    assert knife["boundaries"] == [2]                   # 2 training records per file
    assert len(knife["p"]["use"]) == 5                  # initial + 2 + 2
    assert (tmp_path / "fig7_habits_single.png").exists()


def test_bad_records_fail_with_file_and_line(tmp_path):
    out = intent("experiment", "ablation", "--records", DATA / "bad_task.csv",
                 "--test-size", "1", "--out", tmp_path)
    assert out.returncode == 2
    assert out.stderr.count("\n") == 1
    assert "bad_task.csv:3: task 'pourOut' is not a task of knife" in out.stderr
    out = intent("experiment", "ablation", "--records", DATA / "bad_step.csv", "--out",
                 tmp_path)
    assert out.returncode == 2 and "bad_step.csv:3: step 'two'" in out.stderr
    out = intent("experiment", "ablation", "--records", DATA / "tiny_knife.csv", "--out",
                 tmp_path)
    assert out.returncode == 2 and "needs more than the 10 test records" in out.stderr


@pytest.fixture(scope="module")
def full_run(tmp_path_factory):
    """The committed setting (three simulated subjects, 110 records per group, seed 0),
    with 3 replication seeds instead of 10 to keep the test short: development seeds
    100-102, not the final figures' 1000-1009."""
    out_dir = tmp_path_factory.mktemp("all")
    out = intent("experiment", "all", "--json", "--out", out_dir, "--replications", "3",
                 "--replication-seed", "100")
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout), out_dir


def test_full_run_shows_the_issue_claims(full_run):
    result, _ = full_run
    ab = result["ablation"]
    for kind in ("single", "multi"):
        e1, e2, e3, oracle = (ab[kind][m]["mean"] for m in METHODS)
        assert e3 <= 1.10 * e2, kind
        assert e3 < e1, kind
        assert e2 <= 1.15 * oracle, kind
        assert ab[kind]["oracle"]["source"] == "generator"
        assert ab[kind]["random"]["mean"] > e2          # learning beats a random order
    ts = result["timesteps"]
    assert ts["all"]["E2"]["50"]["mean"] < ts["all"]["E2"]["5"]["mean"]
    assert ts["single"]["E2"]["50"]["mean"] < ts["single"]["E2"]["5"]["mean"]
    rep = result["replications"]
    assert rep["seeds"] == [100, 101, 102]
    for kind in ("single", "multi"):
        claims = rep[kind]["claims_hold"]
        assert claims["E3 <= 1.10 * E2"] == claims["E3 < E1"] == 3, kind
        assert claims["E2 <= 1.15 * oracle"] == 3, kind
        # the default E3 (the frequencies policy, on Eq. 2) needs no more than E2 at every
        # training length, on the mean over the seeds
        fusion = {c["claim"]: c for c in rep[kind]["fusion"]["claims"]}
        assert fusion["E3 <= E2 after full training (all subjects)"]["holds"] == 3, kind
        steps = rep[kind]["steps"]
        for length in ("5", "15", "50", "full"):
            assert steps["E3"][length]["mean"] <= steps["E2"][length]["mean"], (kind, length)
    # for single objects it lives through fewer interactions than habits alone, on the
    # paper's learner and on the best other one, on every seed
    fusion = {c["claim"]: c for c in rep["single"]["fusion"]["claims"]}
    assert fusion["E3 lived < E2 lived"]["holds"] == 3
    assert fusion["E3 lived < E2[changepoint] lived"]["holds"] == 3
    # every learner with E2 and E3 on it, the default (Eq. 2) named plainly
    assert "E3[changepoint]" in ab["single"] and "E2[changepoint]" in ab["single"]
    assert "E3[eq2]" not in ab["single"] and "E2[eq2]" not in ab["single"]
    # the paper's fixed-interval fusion is kept beside it, and the comparisons are paired
    assert "E3[point]" in ab["single"] and "E3[point]" in rep["single"]["methods"]
    e3_e2 = rep["single"]["fusion"]["E3 - E2"]
    assert set(e3_e2) == {"lived", "full", "5", "15", "50"} and e3_e2["lived"]["seeds"] == 3
    # three seeds are no whole set of ten: none judged as one
    assert rep["single"]["fusion"]["sets"]["E3"]["of"] == 0 == \
        rep["single"]["fusion"]["sets"]["oracle"]["of"]
    assert ab["single"]["E3"]["mean"] <= ab["single"]["E2"]["mean"]


def test_the_expected_counts_are_the_tests_without_its_noise(full_run):
    """In expectation under the truth the oracle's count is the first subject's own
    distributions ranked (Σ_i i·p_(i), the mean over the groups): the same after every
    length, on every seed and in the time-steps experiment."""
    from intent.harness.experiments import subjects as sim
    result, _ = full_run
    first = sim.subjects(3)[0]

    def ranked(dist):
        return sum(i * p for i, p in enumerate(sorted(dist.values(), reverse=True), start=1))

    rep, ts = result["replications"], result["timesteps"]
    for kind, size in (("single", 1), ("multi", 2)):
        groups = [ranked(d) for g, d in first.distributions.items() if len(g) == size]
        oracle = sum(groups) / len(groups)
        for length in ("5", "15", "50", "full"):
            assert rep[kind]["expected"]["oracle"][length]["mean"] == pytest.approx(oracle)
            assert rep[kind]["expected"]["oracle"][length]["std"] == pytest.approx(0, abs=1e-12)
            assert ts["expected"][kind]["oracle"][length] == pytest.approx(oracle)
            # nothing beats the truth in expectation
            for m in ("E2", "E3", "E2[changepoint]"):
                assert rep[kind]["expected"][m][length]["mean"] >= oracle - 1e-9, (kind, m)
        paired = rep[kind]["fusion"]["E3 - E2, expected under the truth"]
        assert set(paired) == {"5", "15", "50", "full"} and paired["5"]["seeds"] == 3
        claims = {c["claim"] for c in rep[kind]["fusion"]["claims"]}
        assert "E3 <= 0.90 * E2 after 5, expected under the truth" in claims
    # single objects after 5 steps: the default E3 below E2 in expectation on every seed
    assert rep["single"]["fusion"]["E3 - E2, expected under the truth"]["5"]["lower"] == 3


def test_full_run_writes_every_figure_and_the_report(full_run):
    result, out_dir = full_run
    for name in ("fig7_habits_single", "fig8_habits_multi", "fig9_timesteps", "fig10_lr",
                 "fig11_action_intent", "fig12_action_sequence", "fig13_ablation",
                 "fig14_learners", "fig15_replications", "fig16_fusion_paired"):
        assert (out_dir / f"{name}.png").stat().st_size > 1000, name
    for part in ("habits", "timesteps", "lr", "ablation", "replications"):
        assert json.loads((out_dir / f"{part}.json").read_text()) == result[part]
    report = (out_dir / "report.md").read_text()
    assert "3.225" in report and "| E3 |" in report    # the paper's numbers beside ours
    assert "| E3[point] | OT + OA + D-S, the paper's fixed intervals on Eq. 2 |" in report
    assert "| E3[changepoint] | OT + OA + D-S, the frequencies policy on the changepoint " \
        "learner |" in report
    assert "on the `eq2` habit learner" in report
    assert "### The fusion against habits alone, paired per seed" in report
    # the generated subjects are written out and read back as records files
    assert sorted(p.name for p in (out_dir / "subjects").iterdir()) == [
        "subject1.csv", "subject2.csv", "subject3.csv"]


def test_replications_write_no_subjects_they_did_not_measure(tmp_path):
    """replications measures its own seeds' subjects only: it writes no subjects/ (those of
    --seed would be data it never used); an experiment on the configured stream writes them."""
    small = ("--subjects", "1", "--records-per-group", "16", "--no-progress", "--json")
    out = intent("experiment", "replications", "--replications", "1", "--replication-seed",
                 "100", "--out", tmp_path / "rep", *small)
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["seeds"] == [100]
    assert (tmp_path / "rep" / "replications.json").exists()
    assert not (tmp_path / "rep" / "subjects").exists()
    # its tables on their own, as report.md of `all` has them
    tables = (tmp_path / "rep" / "replications.md").read_text()
    assert tables.startswith("# Replications over 1 seeds") and "| E3[point] |" in tables
    out = intent("experiment", "ablation", "--out", tmp_path / "abl", *small)
    assert out.returncode == 0, out.stderr
    assert [p.name for p in (tmp_path / "abl" / "subjects").iterdir()] == ["subject1.csv"]


def test_the_report_describes_the_policy_that_ran(tmp_path):
    from intent.reasoning.policy import MECHANISMS, MODES
    assert set(MECHANISMS) == set(MODES)                 # every policy can be described
    out = intent("experiment", "all", "--policy", "yielding", "--subjects", "1",
                 "--records-per-group", "16", "--replications", "1", "--replication-seed",
                 "100", "--no-progress", "--out", tmp_path)
    assert out.returncode == 0, out.stderr
    report = (tmp_path / "report.md").read_text()
    assert "under the `yielding` evidence policy, which " + MECHANISMS["yielding"] in report
    assert "(the default)" not in report
    assert MECHANISMS["frequencies"] not in report      # not the default's mechanism


def test_lr_sweep_follows_the_learning_rate(full_run):
    lr = full_run[0]["lr"]
    assert lr["group"] == "knife" and lr["task"] == "use"
    end1, end2 = lr["boundaries"]                       # subject 1 ends, subject 2 ends
    # after 5 steps of subject 1 (who mostly cuts), a larger α has moved p(use) further
    early = [lr["p"][str(a)][5] for a in lr["alphas"]]
    assert early[0] < early[2] < early[-1]
    # and the switch to subject 2 (who rarely cuts) lowers p(use) for every α
    for a in lr["alphas"]:
        p = lr["p"][str(a)]
        assert p[end2] < p[end1]


def test_all_on_a_file_of_pairs_only_skips_what_it_cannot_do(tmp_path):
    rows = ["step,objects,task"] + [f"{k},knife+table,{'use' if k % 3 else 'place'}"
                                    for k in range(1, 16)]
    path = tmp_path / "pairs.csv"
    path.write_text("\n".join(rows) + "\n")
    out = intent("experiment", "all", "--records", path, "--out", tmp_path / "o",
                 "--json", "--no-progress")
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout)
    assert result["ablation"]["single"]["E1"]["n"] == 0
    assert result["ablation"]["multi"]["E2"]["n"] == 50
    assert "no records of group knife" in result["lr"]["skipped"]
    assert result["replications"]["seeds"] == []
    report = (tmp_path / "o" / "report.md").read_text()
    assert "Skipped: no records of group knife" in report and "n/a" in report


def test_generated_subjects_read_back_from_csv_give_the_same_numbers(full_run, tmp_path):
    result, out_dir = full_run
    files = [out_dir / "subjects" / f"subject{k}.csv" for k in (1, 2, 3)]
    args = [a for f in files for a in ("--records", f)]
    out = intent("experiment", "ablation", *args, "--json", "--out", tmp_path, "--no-progress")
    assert out.returncode == 0, out.stderr
    again = json.loads(out.stdout)
    for kind in ("single", "multi"):
        for method, entry in again[kind].items():
            if method != "oracle":           # without the generator: test frequencies
                assert entry["mean"] == result["ablation"][kind][method]["mean"], method
        assert again[kind]["oracle"]["source"] == "test records"
        # the in-sample oracle knows the test records themselves: never worse
        assert again[kind]["oracle"]["mean"] <= result["ablation"][kind]["oracle"]["mean"]


def test_policy_chooses_e3_and_the_others_stay_beside_it(full_run, tmp_path):
    result, _ = full_run
    out = intent("experiment", "ablation", "--policy", "shared", "--json", "--out", tmp_path,
                 "--no-progress")
    assert out.returncode == 0, out.stderr
    shared = json.loads(out.stdout)
    for kind in ("single", "multi"):
        assert shared[kind]["E3"] == result["ablation"][kind]["E3[shared]"]
        assert shared[kind]["E3[frequencies]"] == result["ablation"][kind]["E3"]
        # the paper's fusion stays on the paper's learner whichever policy E3 has
        assert shared[kind]["E3[point]"] == result["ablation"][kind]["E3[point]"]
    bad = intent("experiment", "ablation", "--policy", "fuzzy", "--out", tmp_path)
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1
    assert ("--policy fuzzy: expected one of point, reliability, yielding, shared, "
            "frequencies") in bad.stderr
