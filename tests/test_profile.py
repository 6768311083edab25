"""User profiles on disk: creation, refusal of bad files (left untouched), locking, two
writers, and the crash test (SIGKILL during writes)."""
import fcntl
import json
import os
import random
import signal
import subprocess
import sys
import textwrap
import time

import pytest

from intent.errors import IntentError, ProfileError
from intent.habits import DEFAULT_LEARNER, DirichletMixtureLearner, Eq2Learner, make_learner
from intent.profile import FORMAT, VERSION, Profile
from test_habits_preferences import two_ways_to_pass  # noqa: F401 (the fixture)

PRIORS = {"use": 0.9, "pass": 0.8, "grasp": 0.6}


def test_open_creates_records_and_a_second_open_sees_it(tmp_path):
    path = tmp_path / "alice.json"
    profile = Profile.open(path)
    assert path.exists() and profile.history == () and profile.learner.name == DEFAULT_LEARNER
    p = profile.record("knife", PRIORS, "use")
    assert p["use"] == pytest.approx(0.19)                   # Eq. 2: 0.9·0.1 + 0.1·1
    data = json.loads(path.read_text())
    assert data["format"] == FORMAT and data["version"] == VERSION
    again = Profile.open(path)
    assert again.history == ({"step": 1, "group": "knife", "task": "use", "priors": PRIORS},)
    assert again.habits() == profile.habits() == {(("knife",), t): pytest.approx(v)
                                                  for t, v in p.items()}
    assert os.stat(path).st_mode & 0o777 == 0o600


def test_learner_choice_is_stored_and_checked(tmp_path):
    path = tmp_path / "bob.json"
    Profile.open(path, learner=DirichletMixtureLearner()).record(("bottle", "mug"),
                                                                 PRIORS, "pass")
    again = Profile.open(path)
    assert isinstance(again.learner, DirichletMixtureLearner)
    assert Profile.open(path, learner=DirichletMixtureLearner()).revision == again.revision
    with pytest.raises(ProfileError, match="holds learner dirichlet-mix"):
        Profile.open(path, learner=Eq2Learner())


def test_replay_feeds_the_history_to_another_learner(tmp_path):
    profile = Profile.open(tmp_path / "c.json")
    for task in ["use", "use", "pass", "grasp", "use"]:
        profile.record("knife", PRIORS, task)
    replayed = profile.replay(make_learner())
    assert replayed.to_dict() == profile.learner.to_dict()


def test_a_failed_record_changes_neither_memory_nor_disk(tmp_path):
    path = tmp_path / "d.json"
    profile = Profile.open(path)
    profile.record("knife", PRIORS, "use")
    before, state = path.read_bytes(), profile.learner.to_dict()
    with pytest.raises(IntentError, match="accepted task 'fly' is not one of its tasks"):
        profile.record("knife", PRIORS, "fly")
    assert path.read_bytes() == before and profile.learner.to_dict() == state
    assert len(profile.history) == 1


def test_missing_directory_is_a_clear_error(tmp_path):
    with pytest.raises(ProfileError, match="does not exist"):
        Profile.open(tmp_path / "nowhere" / "p.json")


# --- refused and untouched ----------------------------------------------------------------

def valid_profile_bytes(tmp_path) -> bytes:
    path = tmp_path / "template.json"
    Profile.open(path).record("knife", PRIORS, "use")
    return path.read_bytes()


def mutate(raw: bytes, **changes) -> bytes:
    data = json.loads(raw)
    for key, value in changes.items():
        data[key] = value
    return json.dumps(data).encode()


def drop(raw: bytes, key: str) -> bytes:
    data = json.loads(raw)
    del data[key]
    return json.dumps(data).encode()


def atom(**changes) -> dict:
    return {"object": "knife", "part": "holdingPart", "action": "grasp", "accepted": 1,
            "refused": 0, **changes}


BAD_FILES = {
    "truncated": (lambda good: good[: len(good) // 2], r"user\.json:\d+: not valid JSON"),
    "empty": (lambda good: b"", "not valid JSON"),
    "binary": (lambda good: b"\xff\xfe\x00garbage", "not UTF-8"),
    "foreign": (lambda good: b'{"name": "some other app", "settings": {}}', "not a profile"),
    "a list": (lambda good: b"[1, 2, 3]", "not a profile"),
    "newer": (lambda good: mutate(good, version=VERSION + 1), "newer than this program"),
    "bad version": (lambda good: mutate(good, version="one"), "version"),
    "bad learner": (lambda good: mutate(good, learner={"name": "magic"}), "unknown learner"),
    "bad history": (lambda good: mutate(good, history=[{"step": 5}]), r"history\[0\]\.step"),
    "no preferences": (lambda good: drop(good, "preferences"), "field preferences: missing"),
    "preferences not an object": (lambda good: mutate(good, preferences=[1]),
                                  "preferences: expected an object"),
    "preferences not a list": (lambda good: mutate(good, preferences={"knife": {}}),
                               r"preferences\.knife: expected a list"),
    "negative count": (lambda good: mutate(good, preferences={"knife": [atom(accepted=-1)]}),
                       r"preferences\.knife\[0\]\.accepted: expected a count"),
    "boolean count": (lambda good: mutate(good, preferences={"knife": [atom(refused=True)]}),
                      r"preferences\.knife\[0\]\.refused"),
    "nameless part": (lambda good: mutate(good, preferences={"knife": [atom(part="")]}),
                      r"preferences\.knife\[0\]\.part: expected a name"),
    "another object": (lambda good: mutate(good, preferences={"knife": [atom(object="mug")]}),
                       "'mug' is not in group knife"),
    "twice": (lambda good: mutate(good, preferences={"knife": [atom(), atom()]}),
              r"preferences\.knife\[1\]: grasp\(knife, holdingPart\) listed twice"),
    "bad actions": (lambda good: mutate(good, history=[
        {"step": 1, "group": "knife", "task": "use", "priors": {"use": 0.9},
         "actions": [["knife", "holdingPart"]]}]), r"history\[0\]\.actions"),
}


@pytest.mark.parametrize("kind", sorted(BAD_FILES))
def test_bad_files_are_refused_with_one_line_and_left_untouched(tmp_path, kind):
    make, message = BAD_FILES[kind]
    path = tmp_path / "user.json"
    path.write_bytes(make(valid_profile_bytes(tmp_path)))
    os.utime(path, ns=(1_000_000_000, 1_000_000_000))
    before = (path.read_bytes(), os.stat(path).st_mtime_ns)
    listing = sorted(os.listdir(tmp_path))
    for attempt in (lambda: Profile.open(path), lambda: Profile.load(path),
                    lambda: Profile.open(path, learner=Eq2Learner())):
        with pytest.raises(ProfileError, match=message) as info:
            attempt()
        text = str(info.value)
        assert str(path) in text and "\n" not in text and "untouched" in text
    assert (path.read_bytes(), os.stat(path).st_mtime_ns) == before
    assert sorted(os.listdir(tmp_path)) == listing


# --- locking and two writers --------------------------------------------------------------

def test_a_held_lock_makes_a_second_writer_fail_clearly_after_waiting(tmp_path):
    path = tmp_path / "e.json"
    profile = Profile.open(path, lock_timeout=0.2)
    before = path.read_bytes()
    with open(str(path) + ".lock", "w") as holder:
        fcntl.flock(holder, fcntl.LOCK_EX)
        holder.write("4242\n")
        holder.flush()
        t0 = time.monotonic()
        with pytest.raises(ProfileError, match=r"locked by another writer \(pid 4242\)"):
            profile.record("knife", PRIORS, "use")
        assert time.monotonic() - t0 >= 0.2
        assert path.read_bytes() == before and profile.history == ()
    profile.record("knife", PRIORS, "use")  # released: the next write goes through
    assert len(Profile.open(path).history) == 1


WRITER = textwrap.dedent("""
    import sys
    from intent.profile import Profile
    path, task, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
    priors = {"use": 0.9, "pass": 0.8, "grasp": 0.6}
    profile = Profile.open(path)
    for _ in range(n):
        profile.record(("knife", "table"), priors, task)
""")


def test_two_writers_at_once_lose_nothing(tmp_path):
    path = tmp_path / "shared.json"
    Profile.open(path)
    n = 25
    writers = [subprocess.Popen([sys.executable, "-c", WRITER, str(path), task, str(n)])
               for task in ("use", "pass")]
    for w in writers:
        assert w.wait(timeout=60) == 0
    profile = Profile.open(path)
    tasks = [r["task"] for r in profile.history]
    assert len(tasks) == 2 * n and tasks.count("use") == n and tasks.count("pass") == n
    assert [r["step"] for r in profile.history] == list(range(1, 2 * n + 1))
    # the learner is exactly the replay of the interleaved history: no update was lost
    assert profile.replay(make_learner()).to_dict() == profile.learner.to_dict()
    assert profile.revision == 2 * n + 1


def test_save_refuses_to_overwrite_another_writers_work(tmp_path):
    path = tmp_path / "f.json"
    mine, theirs = Profile.open(path), Profile.open(path)
    theirs.record("knife", PRIORS, "pass")
    mine.learner.update("knife", PRIORS, "use")
    with pytest.raises(ProfileError, match="changed on disk by another writer"):
        mine.save()
    assert [r["task"] for r in Profile.open(path).history] == ["pass"]
    # record() merges instead: it re-reads under the lock and applies its step on top
    mine.record("knife", PRIORS, "grasp")
    assert [r["task"] for r in Profile.open(path).history] == ["pass", "grasp"]


# --- the crash test -----------------------------------------------------------------------

CRASHER = textwrap.dedent("""
    import random, sys
    from intent.profile import Profile
    tasks = ("use", "pass", "grasp")
    priors = {"use": 0.9, "pass": 0.8, "grasp": 0.6}
    profile = Profile.open(sys.argv[1])
    step = len(profile.history)
    print("ready", step, flush=True)
    while True:
        task = tasks[random.Random(step).randrange(3)]   # the task of a step: a function of it
        profile.record("knife" if step % 2 else ("bottle", "mug"), priors, task)
        step += 1
        print(step, flush=True)                              # acknowledged: it is on disk
""")


def expected_task(step_index: int) -> str:
    return ("use", "pass", "grasp")[random.Random(step_index).randrange(3)]


# 40 kills in `make test`; INTENT_KILL_TRIALS=1000 for the long run (docs/habits.md)
KILL_TRIALS = int(os.environ.get("INTENT_KILL_TRIALS", "40"))


def test_sigkill_during_writes_leaves_the_old_or_the_new_complete_profile(tmp_path):
    path = tmp_path / "crash.json"
    rng = random.Random(1992)
    acknowledged, kills_mid_save = 0, 0
    for _ in range(KILL_TRIALS):
        child = subprocess.Popen([sys.executable, "-c", CRASHER, str(path)],
                                 stdout=subprocess.PIPE, text=True)
        ready = child.stdout.readline().split()
        assert ready[0] == "ready" and int(ready[1]) == acknowledged
        # let it record 1-3 steps (whatever the machine's speed), then kill it at a random
        # moment of the following ones
        acks = [int(child.stdout.readline()) for _ in range(rng.randint(1, 3))]
        time.sleep(rng.uniform(0.0, 0.03))
        child.send_signal(signal.SIGKILL)
        acks += [int(x) for x in child.stdout.read().split()]
        child.wait()
        child.stdout.close()
        # a temporary left behind: the kill hit a save between creating it and the rename
        kills_mid_save += any(p.name.endswith(".tmp") for p in tmp_path.iterdir())
        profile = Profile.open(path)        # loads: never half-written
        n = len(profile.history)
        # nothing acknowledged is lost; at most the one step in flight got in as well
        assert acks[-1] <= n <= acks[-1] + 1
        acknowledged = n
        assert [r["task"] for r in profile.history] == [expected_task(i) for i in range(n)]
        assert profile.replay(make_learner()).to_dict() == profile.learner.to_dict()
    print(f"\n{KILL_TRIALS} kills, {kills_mid_save} inside a save, {acknowledged} steps on disk")
    assert acknowledged >= KILL_TRIALS
    assert kills_mid_save >= 1  # the test did hit writes in progress (about 1 kill in 4 does)
    # temporaries of killed writers are cleared by the next write
    Profile.open(path).record("knife", PRIORS, "use")
    assert [p.name for p in tmp_path.iterdir() if p.name.endswith(".tmp")] == []

def test_habits_and_profiles_import_nothing_heavy():
    code = ("import sys, intent.profile, intent.habits; "
            "print(','.join(m for m in ('problog', 'pysdd', 'torch', 'mujoco', 'cv2', 'numpy') "
            "if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""


def test_unreadable_or_odd_paths_are_profile_errors(tmp_path):
    (tmp_path / "adir").mkdir()
    with pytest.raises(ProfileError, match="cannot read"):
        Profile.open(tmp_path / "adir")


def test_memory_follows_the_disk_when_a_write_fails_before_or_after_the_rename(tmp_path,
                                                                               monkeypatch):
    import intent.profile as profile_module
    path = tmp_path / "g.json"
    profile = Profile.open(path)
    profile.record("knife", PRIORS, "use")
    real_write = profile_module._atomic_write

    def fails_before(p, data):
        raise OSError(28, "No space left on device")

    def fails_after(p, data):  # the rename landed, the directory fsync failed
        real_write(p, data)
        raise OSError(5, "Input/output error")

    monkeypatch.setattr(profile_module, "_atomic_write", fails_before)
    with pytest.raises(ProfileError, match="No space left"):
        profile.record("knife", PRIORS, "pass")
    assert [r["task"] for r in profile.history] == ["use"]
    monkeypatch.setattr(profile_module, "_atomic_write", fails_after)
    with pytest.raises(ProfileError, match="Input/output error"):
        profile.record("knife", PRIORS, "grasp")
    on_disk = Profile.open(path)
    assert [r["task"] for r in on_disk.history] == ["use", "grasp"]
    assert profile.learner.to_dict() == on_disk.learner.to_dict()
    assert profile.revision == on_disk.revision
    monkeypatch.setattr(profile_module, "_atomic_write", real_write)
    profile.record("knife", PRIORS, "use")
    assert [r["task"] for r in Profile.open(path).history] == ["use", "grasp", "use"]


# --- the schema: version 3, action preferences and ways, migration of versions 1 and 2 ------

DATA = os.path.join(os.path.dirname(__file__), "data")
V1 = os.path.join(DATA, "profile_v1.json")


def test_a_record_with_its_sequence_learns_the_action_preferences(tmp_path):
    path = tmp_path / "e.json"
    profile = Profile.open(path)
    use = [("knife", "holdingPart", "grasp"), ("knife", "cuttingPart", "cutWith")]
    profile.record("knife", PRIORS, "use", actions=use)
    profile.record("knife", PRIORS, "grasp", actions=use[:1])
    profile.record("knife", PRIORS, "pass")                     # a yes naming a task only
    data = json.loads(path.read_text())
    assert data["version"] == 3
    assert data["preferences"] == {"knife": [
        {"object": "knife", "part": "holdingPart", "action": "grasp", "accepted": 2,
         "refused": 0},
        {"object": "knife", "part": "cuttingPart", "action": "cutWith", "accepted": 1,
         "refused": 0},
        {"task": "use", "object": "knife", "part": "holdingPart", "action": "grasp",
         "accepted": 1, "refused": 0},
        {"task": "use", "object": "knife", "part": "cuttingPart", "action": "cutWith",
         "accepted": 1, "refused": 0},
        {"task": "grasp", "object": "knife", "part": "holdingPart", "action": "grasp",
         "accepted": 1, "refused": 0}]}
    assert data["history"][0]["actions"] == [list(a) for a in use]
    assert "actions" not in data["history"][2]
    again = Profile.open(path)
    assert again.preferences == profile.preferences
    assert again.preferences.counts("knife")[use[0]] == (2, 0)
    assert again.learner.acceptances("knife") == {"use": 1, "grasp": 1, "pass": 1}
    # the answers that named their sequence (the ways' N_T), recounted from the history
    assert profile.preferences.answers("knife") == {"use": 1, "grasp": 1}
    assert again.preferences.answers("knife") == {"use": 1, "grasp": 1}


def test_a_failed_record_rolls_the_preferences_back(tmp_path):
    profile = Profile.open(tmp_path / "f.json")
    profile.record("knife", PRIORS, "use", actions=[("knife", "holdingPart", "grasp")])
    before = profile.preferences.to_dict()
    with pytest.raises(IntentError, match="accepted task 'fly' is not one of its tasks"):
        profile.record("knife", PRIORS, "fly", actions=[("knife", "holdingPart", "grasp")])
    with pytest.raises(IntentError, match="part-action must be"):
        profile.record("knife", PRIORS, "use", actions=[("knife", "holdingPart")])
    assert profile.preferences.to_dict() == before
    assert profile.preferences.answers("knife") == {"use": 1}


def test_a_version_1_profile_loads_untouched_and_ranks_exactly_as_before(tmp_path):
    """tests/data/profile_v1.json was written by the code before version 2 (main 1791bfa);
    profile_v1_ranks.json holds what that code ranked with it (Reasoner seed 0)."""
    from intent.reasoner import Reasoner
    path = tmp_path / "old.json"
    raw = open(V1, "rb").read()
    path.write_bytes(raw)
    stored = json.loads(raw)
    assert stored["version"] == 1 and "preferences" not in stored
    profile = Profile.load(path)
    assert profile.learner.to_dict() == stored["learner"]        # the habits as they were
    assert list(profile.history) == stored["history"]
    assert profile.revision == stored["revision"]
    assert profile.preferences.groups() == ()                    # none learned in version 1
    assert path.read_bytes() == raw                               # loading writes nothing
    expected = json.load(open(os.path.join(DATA, "profile_v1_ranks.json")))
    for name, scene in expected["scenes"].items():
        # as that code ranked: one Reasoner per scene, fused then task (one RNG in turn)
        reasoner = Reasoner(profile=path, seed=0, policy="point")   # that code's policy
        assert reasoner.rank(scene) == expected["ranks"][name]["fused"], name
        assert reasoner.rank(scene, mode="task") == expected["ranks"][name]["task"], name
    assert path.read_bytes() == raw                               # ranking writes nothing


def test_a_version_2_profile_of_the_code_before_keeps_its_learner_and_ranks_as_before(tmp_path):
    """tests/data/profile_v2_eq2.json was written by the code before the changepoint learner
    and the shared policy (main ade0219), 15 answers over five groups; profile_v2_ranks.json
    holds what that code ranked with it (one Reasoner(profile, seed=0) per scene, its
    default policy, yielding). It keeps its Eq. 2 learner and ranks exactly as it did."""
    from intent.reasoner import Reasoner
    path = tmp_path / "old.json"
    raw = open(os.path.join(DATA, "profile_v2_eq2.json"), "rb").read()
    path.write_bytes(raw)
    stored = json.loads(raw)
    assert stored["version"] == 2 and stored["learner"]["name"] == "eq2" == DEFAULT_LEARNER
    assert Profile.load(path).learner.to_dict() == stored["learner"]
    expected = json.load(open(os.path.join(DATA, "profile_v2_ranks.json")))
    for name, scene in expected["scenes"].items():
        reasoner = Reasoner(profile=path, seed=0, policy="yielding")   # that code's default
        assert reasoner.rank(scene) == expected["ranks"][name]["fused"], name
        assert reasoner.rank(scene, mode="task") == expected["ranks"][name]["task"], name
    assert path.read_bytes() == raw                               # ranking writes nothing


def test_a_version_2_profile_of_the_code_before_gets_the_default_policys_frequencies(tmp_path):
    """The same file under today's default policy: no field is added or migrated, the
    user's frequencies are rebuilt from its history in order, and ranking writes nothing."""
    from intent.frequencies import UserFrequencies
    from intent.reasoner import Reasoner
    path = tmp_path / "old.json"
    raw = open(os.path.join(DATA, "profile_v2_eq2.json"), "rb").read()
    path.write_bytes(raw)
    stored = json.loads(raw)
    expected = UserFrequencies.from_history(stored["history"])
    reasoner = Reasoner(profile=path, seed=0)
    scenes = json.load(open(os.path.join(DATA, "profile_v2_ranks.json")))["scenes"]
    for name, scene in scenes.items():
        group = tuple(o["name"] for o in scene["objects"])
        priors = reasoner.priors(scene)
        user = reasoner.user_evidence(group, priors)
        assert user.frequencies == expected.frequencies(group, priors), name
        assert user.current == expected.current(group), name
        ranked = reasoner.rank(scene)
        assert sorted(c["task"] for c in ranked) == sorted(priors), name
    assert path.read_bytes() == raw


def test_a_version_2_profile_of_todays_code_before_ways_loads_and_ranks_as_before(
        tmp_path, two_ways_to_pass):
    """tests/data/profile_v2_ways.json was written by the last version-2 code (main c8129c6)
    on the rule base with a second way to pass a knife (r90, tests/test_habits_preferences.py):
    13 answers — the knife passed by the blade, the handle way refused while it came first,
    and cuts between the passes; the mug; the remote. profile_v2_ways_ranks.json holds what
    that code ranked with it (one Reasoner(rule base, profile, seed=0) per scene, the
    default policy). Migrated to version 3 it keeps the group's acceptances, gets its ways'
    acceptances from its history, and ranks exactly as it did every scene whose tasks have
    one way each. Its refusals (the handle grasp's 4, one at each blade pass) were counted
    against the group, the cuts' handle grasp too; each is at a pass the history holds, which
    the ranking counts as a refusal of the handle way of passing, so the group keeps none of
    them, and the knife's two ways of passing are ordered by the passes (all four by the
    blade), where that code put the handle way first."""
    from intent.reasoner import Reasoner
    logic = two_ways_to_pass
    path = tmp_path / "old.json"
    raw = open(os.path.join(DATA, "profile_v2_ways.json"), "rb").read()
    path.write_bytes(raw)
    stored = json.loads(raw)
    assert stored["version"] == 2
    assert {"object": "knife", "part": "holdingPart", "action": "grasp", "accepted": 4,
            "refused": 4} in stored["preferences"]["knife"]           # per group, in v2
    profile = Profile.load(path)
    assert profile.learner.to_dict() == stored["learner"]
    assert list(profile.history) == stored["history"]
    for group, entries in stored["preferences"].items():
        # the acceptances as they were; of the refusals, those beyond the group's answers
        # that named a sequence without the part-action
        named = [r for r in stored["history"] if r["group"] == group and "actions" in r]
        assert profile.preferences.counts(group) == {
            (e["object"], e["part"], e["action"]): (
                e["accepted"],
                max(0, e["refused"] - sum([e["object"], e["part"], e["action"]]
                                          not in r["actions"] for r in named)))
            for e in entries}
    assert profile.preferences.counts("knife")[("knife", "holdingPart", "grasp")] == (4, 0)
    # each way's acceptances are its task's accepted sequences in the history
    for group in stored["preferences"]:
        expected = {}
        for r in stored["history"]:
            if r["group"] == group and "actions" in r:
                for atom in map(tuple, r["actions"]):
                    yes = expected.setdefault(r["task"], {}).get(atom, (0, 0))[0]
                    expected[r["task"]][atom] = (yes + 1, 0)
        assert profile.preferences.ways(group) == expected, group
    ranks = json.load(open(os.path.join(DATA, "profile_v2_ways_ranks.json")))
    for name, scene in ranks["scenes"].items():
        reasoner = Reasoner(logic, profile=path, seed=0)
        ranked, before = reasoner.rank(scene), ranks["ranks"][name]
        if name != "knife":
            assert ranked == before, name
            continue
        rules = [c["rule"] for c in ranked]
        assert sorted(rules) == sorted(c["rule"] for c in before)
        assert [c["rule"] for c in before].index("r90") < [c["rule"] for c in before].index("r7")
        assert rules.index("r7") < rules.index("r90")           # the blade way, as answered
    assert path.read_bytes() == raw                               # loading writes nothing
    # the next answer writes version 3, with the group's counts as migrated
    reasoner = Reasoner(logic, profile=path, seed=0)
    knife = ranks["scenes"]["knife"]
    ranked = reasoner.rank(knife)
    blade = [c["rule"] for c in ranked].index("r7")
    reasoner.feedback(knife, ranked[blade], refused=ranked[:blade])
    data = json.loads(path.read_text())
    assert data["version"] == 3 and data["history"][:-1] == stored["history"]
    handle, cut = ("knife", "holdingPart", "grasp"), ("knife", "cuttingPart", "grasp")
    assert Profile.load(path).preferences.counts("knife")[handle] == (4, 0)
    assert Profile.load(path).preferences.ways("knife")["pass"][cut] == (5, 0)


def test_a_version_2_history_that_cannot_give_its_ways_is_refused_naming_the_record(tmp_path):
    data = json.loads(open(os.path.join(DATA, "profile_v2_ways.json"), "rb").read())
    k = next(i for i, r in enumerate(data["history"]) if r["group"] == "knife")
    data["history"][k]["actions"] = [["mug", "holdingPart", "grasp"]]   # on a knife
    path = tmp_path / "odd.json"
    path.write_text(json.dumps(data))
    before = path.read_bytes()
    with pytest.raises(ProfileError, match=rf"odd.json: corrupt profile \(field history\[{k}\]"
                                           r"\.actions: grasp\(mug, holdingPart\) is not of "
                                           r"group knife\); left untouched"):
        Profile.load(path)
    assert path.read_bytes() == before


def test_a_version_1_profile_is_saved_as_version_3_keeping_its_history(tmp_path):
    from intent.reasoner import Reasoner
    path = tmp_path / "old.json"
    path.write_bytes(open(V1, "rb").read())
    stored = json.loads(path.read_text())
    scene = {"objects": [{"name": "knife", "confidence": 0.97}]}
    reasoner = Reasoner(profile=path, seed=0)                   # the default policy
    assert reasoner.rank(scene)                                  # ranks without preferences
    report = reasoner.feedback(scene, "use")
    assert report["actions"] == [["knife", "holdingPart", "grasp"],
                                 ["knife", "cuttingPart", "cutWith"]]
    data = json.loads(path.read_text())
    assert data["version"] == 3 and data["revision"] == stored["revision"] + 1
    assert data["history"][:-1] == stored["history"]
    assert data["history"][-1]["actions"] == report["actions"]
    assert data["preferences"]["knife"][0] == {"object": "knife", "part": "holdingPart",
                                               "action": "grasp", "accepted": 1, "refused": 0}
    replayed = Profile.load(path).replay(make_learner("eq2"))
    assert replayed.to_dict() == Profile.load(path).learner.to_dict()


def test_a_version_1_file_is_checked_against_version_1s_fields(tmp_path):
    path = tmp_path / "odd.json"
    data = json.loads(open(V1, "rb").read())
    data["preferences"] = {}                     # version 1 never wrote this field
    path.write_text(json.dumps(data))
    before = path.read_bytes()
    with pytest.raises(ProfileError, match="unknown field 'preferences' .a version 1 profile"):
        Profile.load(path)
    assert path.read_bytes() == before
