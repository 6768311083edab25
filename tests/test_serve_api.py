"""intent serve's JSON API without the simulated table: the proposals one at a time, the
yes saved, every bad request refused with one line, the token, two clients at once."""
import json
import subprocess
import sys
import threading
from pathlib import Path

import httpx2 as httpx
import pytest
from starlette.testclient import TestClient

from intent.errors import RuleBaseError
from intent.harness.serve.app import build_app
from intent.harness.serve.sentence import (read_action_phrases, read_part_phrases, read_phrases,
                                           sentence, words)
from intent.harness.serve.server import Options, Served, build_controller
from intent.harness.serve.speech import Speech
from intent.rulebase import RuleBase
from test_habits_preferences import two_ways_to_pass  # noqa: F401 (the fixture)

LOCAL = "http://127.0.0.1:8000"
PAIR = ["bottle", "mug"]


@pytest.fixture
def controller(tmp_path):
    c = build_controller(Options(sim=False, profiles=tmp_path / "profiles", user="ann"))
    yield c
    c.close()


@pytest.fixture
def client(controller):
    with TestClient(build_app(controller), base_url=LOCAL) as c:
        yield c


def history(path: Path) -> list:
    return json.loads(path.read_text())["history"]


def one_line_error(response, status: int) -> str:
    assert response.status_code == status, response.text
    body = response.json()
    assert set(body) == {"error"} and body["error"] and "\n" not in body["error"]
    assert "Traceback" not in body["error"]
    return body["error"]


def test_the_state_has_the_documented_shape(client):
    state = client.get("/api/state").json()
    assert {"selected", "proposal", "refused", "execution", "user"} <= set(state)
    assert state["selected"] == [] and state["proposal"] is None and state["refused"] == []
    assert state["execution"] == {"state": "idle", "steps": [], "total": 0}
    assert state["user"] == "ann" and state["sim"] is False and state["camera"] is None


def test_point_answer_no_then_yes_saves_the_habit(client, controller, tmp_path):
    state = client.post("/api/point", json={"objects": PAIR}).json()
    ranked = controller.reasoner.rank({"objects": [{"name": o} for o in PAIR]})
    p = state["proposal"]
    assert state["selected"] == PAIR
    assert {"rank", "task", "rule", "steps", "interval", "mu"} <= set(p)
    assert (p["rank"], p["task"], p["rule"]) == (1, ranked[0]["task"], ranked[0]["rule"])
    assert p["interval"] == [ranked[0]["bel"], ranked[0]["pl"]]
    # the sentence comes from logic/phrases.pl: pourOut on two objects, in pointing order
    assert ranked[0]["task"] == "pourOut"
    assert p["sentence"] == "Pour from the bottle into the mug?"
    assert ["mug", "containingPart"] in p["parts"]

    state = client.post("/api/answer", json={"yes": False, "id": p["id"]}).json()
    assert [r["task"] for r in state["refused"]] == [ranked[0]["task"]]
    second = state["proposal"]
    assert second["rank"] == 2 and second["task"] == ranked[1]["task"]
    assert second["id"] != p["id"]
    profile = tmp_path / "profiles" / "ann.json"
    assert history(profile) == []                     # a no teaches nothing

    state = client.post("/api/answer", json={"yes": True, "id": second["id"]}).json()
    assert state["proposal"] is None and state["accepted"]["task"] == ranked[1]["task"]
    assert state["learned"]["saved"] == str(profile)
    assert [h["task"] for h in history(profile)] == [ranked[1]["task"]]
    assert state["execution"]["state"] == "idle"     # no arm without --sim
    # the answer after the yes is refused: nothing is waiting
    error = one_line_error(client.post("/api/answer", json={"yes": True}), 409)
    assert "nothing is proposed" in error


def test_scene_objects_with_confidences_are_taken_as_given(client):
    objects = [{"name": "knife", "confidence": 0.9, "parts": {"holdingPart": 0.8}}]
    state = client.post("/api/point", json={"objects": objects}).json()
    assert state["scene"]["objects"] == objects and state["proposal"] is not None
    state = client.post("/api/point", json={"objects": []}).json()
    assert state["selected"] == [] and state["proposal"] is None


BAD = [
    # (what, method, path, body as bytes or json, headers, status, words in the error)
    ("malformed JSON", "POST", "/api/point", b'{"objects": [', None, 400, "malformed JSON"),
    ("NaN is not JSON", "POST", "/api/point", b'{"x": NaN, "y": 1}', None, 400, "NaN"),
    ("a key twice", "POST", "/api/answer", b'{"yes": true, "yes": false}', None, 400,
     "duplicate"),
    ("not UTF-8", "POST", "/api/answer", b'{"yes": "\xff"}', None, 400, "UTF-8"),
    ("not an object", "POST", "/api/answer", [True], None, 422, "JSON object"),
    ("unknown object", "POST", "/api/point", {"objects": ["unicorn"]}, None, 422, "unicorn"),
    ("unknown part", "POST", "/api/point",
     {"objects": [{"name": "knife", "parts": {"wing": 1.0}}]}, None, 422, "wing"),
    ("objects not a list", "POST", "/api/point", {"objects": "bottle"}, None, 422, "list"),
    ("neither objects nor a click", "POST", "/api/point", {}, None, 422, "objects"),
    ("a click without --sim", "POST", "/api/point", {"x": 1, "y": 2}, None, 422, "--sim"),
    ("unknown field", "POST", "/api/answer", {"yes": True, "maybe": 1}, None, 422, "maybe"),
    ("yes not a boolean", "POST", "/api/answer", {"yes": "yes"}, None, 422, "true or false"),
    ("answer without a proposal", "POST", "/api/answer", {"yes": True}, None, 409,
     "nothing is proposed"),
    ("bad user name", "POST", "/api/user", {"name": "../etc/passwd"}, None, 422, "user name"),
    ("user without a name", "POST", "/api/user", {}, None, 422, "name"),
    ("reset without --sim", "POST", "/api/reset", {}, None, 422, "--sim"),
    ("no camera without --sim", "GET", "/api/frame.png", None, None, 404, "--sim"),
    ("nothing to say", "GET", "/api/speech.wav", None, None, 409, "nothing is proposed"),
    ("not JSON", "POST", "/api/answer", b"yes=1", {"Content-Type": "text/plain"}, 415, "JSON"),
    ("too long", "POST", "/api/point", {"objects": ["mug"] * 5000}, None, 413, "longer"),
    ("unknown path", "GET", "/api/nothing", None, None, 404, "/api/nothing"),
    ("wrong method", "GET", "/api/answer", None, None, 405, "GET"),
    ("foreign host", "GET", "/api/state", None, {"Host": "evil.example:8000"}, 403, "host"),
    ("foreign origin", "POST", "/api/answer", {"yes": True},
     {"Origin": "http://evil.example"}, 403, "origin"),
]


@pytest.mark.parametrize("what,method,path,body,headers,status,says", BAD,
                         ids=[b[0] for b in BAD])
def test_a_bad_request_is_refused_with_one_line(client, what, method, path, body, headers,
                                                status, says):
    kwargs = {"headers": dict(headers or {})}
    if isinstance(body, bytes):
        kwargs["content"] = body
        kwargs["headers"].setdefault("Content-Type", "application/json")
    elif body is not None:
        kwargs["json"] = body
    error = one_line_error(client.request(method, path, **kwargs), status)
    assert says.lower() in error.lower()
    assert client.get("/api/state").status_code == 200      # still serving


def test_a_stale_proposal_id_is_refused_and_changes_nothing(client):
    first = client.post("/api/point", json={"objects": PAIR}).json()["proposal"]
    client.post("/api/answer", json={"yes": False, "id": first["id"]})
    error = one_line_error(client.post("/api/answer", json={"yes": True, "id": first["id"]}), 409)
    assert f"proposal {first['id']} is not the one waiting" in error
    state = client.get("/api/state").json()
    assert state["accepted"] is None and state["proposal"]["rank"] == 2


def test_the_token_is_needed_everywhere_when_required(controller):
    app = build_app(controller, token="s3cret", hosts=None)
    with TestClient(app, base_url="http://serve.test:8000") as c:
        for path in ("/", "/api/state", "/api/events", "/api/frame.png"):
            assert "token is needed" in one_line_error(c.get(path), 401)
        assert one_line_error(c.get("/api/state", headers={"Authorization": "Bearer nope"}),
                              403) == "wrong token"
        assert one_line_error(c.post("/api/answer?token=nope", json={"yes": True}),
                              403) == "wrong token"
        assert c.get("/api/state", headers={"Authorization": "Bearer s3cret"}).status_code == 200
        assert c.get("/api/state?token=s3cret").status_code == 200
        assert "token is needed" in one_line_error(c.get("/static/app.js"), 401)
        # the page's address sets the token as a cookie for what the browser fetches itself
        page = c.get("/?token=s3cret")
        assert "text/html" in page.headers["content-type"]
        assert "HttpOnly" in page.headers["set-cookie"]
        assert c.get("/static/app.js").status_code == 200
        c.cookies.clear()
        assert c.get("/static/app.js").status_code == 401


def test_users_are_chosen_and_created_with_their_own_profile(client, tmp_path):
    state = client.post("/api/user", json={"name": "bob"}).json()
    assert state["user"] == "bob" and state["users"] == ["ann", "bob"]
    assert (tmp_path / "profiles" / "bob.json").is_file()
    p = client.post("/api/point", json={"objects": PAIR}).json()["proposal"]
    client.post("/api/answer", json={"yes": True, "id": p["id"]})
    assert len(history(tmp_path / "profiles" / "bob.json")) == 1
    assert history(tmp_path / "profiles" / "ann.json") == []
    # a corrupt profile is refused with its problem, and the user stays who it was
    (tmp_path / "profiles" / "eve.json").write_text("{not json")
    assert "eve.json" in one_line_error(client.post("/api/user", json={"name": "eve"}), 422)
    assert client.get("/api/state").json()["user"] == "bob"


def test_answers_from_many_clients_at_once_take_one_yes(tmp_path):
    """Eight clients answer yes to the same proposal at the same moment: one yes is taken
    and saved, seven are told it is gone; then eight no's without an id refuse one proposal
    each, as long as there are proposals, and nothing else happens."""
    controller = build_controller(Options(sim=False, profiles=tmp_path, user="ann"))
    served = Served(controller, port=0).start()
    try:
        base = served.base

        def fire(n, body_of):
            barrier, results = threading.Barrier(n), [None] * n

            def one(k):
                with httpx.Client(base_url=base, timeout=30) as c:
                    barrier.wait()
                    results[k] = c.post("/api/answer", json=body_of(k))
            threads = [threading.Thread(target=one, args=(k,)) for k in range(n)]
            for t in threads:
                t.start()
            for t in threads:
                t.join()
            return results

        with httpx.Client(base_url=base) as c:
            p = c.post("/api/point", json={"objects": PAIR}).json()["proposal"]
        results = fire(8, lambda k: {"yes": True, "id": p["id"]})
        codes = sorted(r.status_code for r in results)
        assert codes == [200] + [409] * 7
        for r in results:
            if r.status_code == 409:
                assert r.json()["error"].startswith(("nothing is proposed", "proposal"))
        assert [h["task"] for h in history(tmp_path / "ann.json")] == [p["task"]]

        with httpx.Client(base_url=base) as c:
            state = c.post("/api/point", json={"objects": ["knife"]}).json()
        n_candidates = state["proposal"]["of"]
        results = fire(8, lambda k: {"yes": False})
        ok = sum(r.status_code == 200 for r in results)
        assert ok == min(8, n_candidates)
        assert all(r.status_code in (200, 409) for r in results)
        with httpx.Client(base_url=base) as c:
            state = c.get("/api/state").json()
        assert len(state["refused"]) == ok and state["accepted"] is None
        assert len(history(tmp_path / "ann.json")) == 1
    finally:
        served.stop()
        controller.close()


def test_the_push_channel_tells_every_change(tmp_path):
    controller = build_controller(Options(sim=False, profiles=tmp_path, user="ann"))
    served = Served(controller, port=0).start()
    try:
        with httpx.Client(base_url=served.base, timeout=30) as c, \
                c.stream("GET", "/api/events") as events:
            assert events.headers["content-type"].startswith("text/event-stream")
            lines = events.iter_lines()
            seen = []

            def next_state():
                kind = None
                for line in lines:
                    if line.startswith("event: "):
                        kind = line[7:]
                    elif line.startswith("data: ") and kind == "state":
                        return json.loads(line[6:])
            seen.append(next_state())
            assert seen[0]["selected"] == []
            with httpx.Client(base_url=served.base) as other:
                other.post("/api/point", json={"objects": PAIR})
            while True:
                state = next_state()
                if state["proposal"] is not None:
                    break
            assert state["selected"] == PAIR and state["version"] > seen[0]["version"]
    finally:
        served.stop()
        controller.close()


def test_sentences_come_from_the_rule_base(tmp_path):
    rb = RuleBase.load()
    phrases = read_phrases(rb)
    assert sentence({"task": "pourIn", "objects": ["mug", "bottle"]}, phrases) == \
        "Pour from the bottle into the mug?"
    assert sentence({"task": "pass", "objects": ["knife"]}, phrases) == "Hand you the knife?"
    # a task without a phrase is said from its own name
    assert sentence({"task": "insertIn", "objects": ["a", "bigBowl", "c"]}, phrases) == \
        "Insert in the a and the big bowl and the c?"
    assert words("cuttingPart") == "cutting part"
    logic = tmp_path / "logic"
    logic.mkdir()
    for f in Path(rb.directory).glob("*.pl"):
        (logic / f.name).write_text(f.read_text())
    (logic / "phrases.pl").write_text("phrase(pourOut, 1, 'pour the {2}').\n")
    with pytest.raises(RuleBaseError, match=r"phrases.pl:1: .*\{2\}.*1 object"):
        read_phrases(RuleBase.load(logic))
    (logic / "phrases.pl").write_text("% x\nphrase(fly, 1, 'fly the {1}').\n")
    with pytest.raises(RuleBaseError, match=r"phrases.pl:2: .*unknown task 'fly'"):
        read_phrases(RuleBase.load(logic))
    for fact, message in [("part_phrase(wingPart, wing).", r"phrases.pl:1: part_phrase/2: "
                                                           r"unknown part wingPart"),
                          ("part_phrase(kite, holdingPart, string).",
                           r"phrases.pl:1: part_phrase/3: unknown object kite"),
                          ("part_phrase(holdingPart, 3).",
                           r"phrases.pl:1: part_phrase/2: the text must be an atom, got 3"),
                          ("action_phrase(fly, soar).",
                           r"phrases.pl:1: action_phrase/2: unknown action fly"),
                          ("action_phrase(grasp, 3).",
                           r"phrases.pl:1: action_phrase/2: the text must be an atom, got 3")]:
        (logic / "phrases.pl").write_text(fact + "\n")
        with pytest.raises(RuleBaseError, match=message):
            read_part_phrases(RuleBase.load(logic))
            read_action_phrases(RuleBase.load(logic))


def test_a_steps_words_are_the_rule_bases_else_its_names(tmp_path):
    rb = RuleBase.load()
    parts = read_part_phrases(rb)
    assert parts[(None, "cuttingPart")] == "blade" and parts[("bottle", "holdingPart")] == "neck"
    step = {"action": "grasp", "part": "holdingPart", "target": None}

    def ways(obj):
        one = {"rule": "a", "task": "pass", "objects": [obj], "steps": [{**step, "object": obj}]}
        other = {**one, "rule": "b", "steps": [{**step, "object": obj, "part": "containingPart"}]}
        return one, other
    knife, knife_body = ways("knife")
    assert sentence(knife, read_phrases(rb), [knife, knife_body], parts) == \
        "Hand you the knife (grasp the knife's handle)?"
    bottle, bottle_body = ways("bottle")
    assert sentence(bottle, read_phrases(rb), [bottle, bottle_body], parts) == \
        "Hand you the bottle (grasp the bottle's neck)?"
    assert sentence(bottle_body, read_phrases(rb), [bottle, bottle_body], parts) == \
        "Hand you the bottle (grasp the bottle's body)?"
    # without part phrases: the part's name in words
    assert sentence(bottle, read_phrases(rb), [bottle, bottle_body]) == \
        "Hand you the bottle (grasp the bottle's holding part)?"
    # the action's words: action_phrase/2, else its name
    actions = read_action_phrases(rb)
    assert actions["grasp"] == "hold" and "cutWith" not in actions
    assert sentence(knife, read_phrases(rb), [knife, knife_body], parts, actions) == \
        "Hand you the knife (hold the knife's handle)?"
    cut = {**knife, "rule": "c", "steps": [{**step, "object": "knife", "action": "cutWith"}]}
    assert sentence(cut, read_phrases(rb), [knife, cut], parts, actions) == \
        "Hand you the knife (cut with the knife's handle)?"


def test_a_second_way_of_the_task_is_said_by_its_differing_step(two_ways_to_pass):
    """A rule base with two ways to pass a knife (tests/test_habits_preferences.py): the
    two proposals read apart; the other tasks read as before."""
    from intent.reasoner import Reasoner
    from test_habits_preferences import KNIFE_SCENE
    logic = two_ways_to_pass
    ranked = Reasoner(logic, seed=0).rank(KNIFE_SCENE)
    phrases = read_phrases(RuleBase.load(logic))
    parts = read_part_phrases(RuleBase.load(logic))
    actions = read_action_phrases(RuleBase.load(logic))
    said = {c["rule"]: sentence(c, phrases, ranked, parts, actions) for c in ranked}
    assert said["r90"] == "Hand you the knife (hold the knife's handle)?"
    assert said["r7"] == "Hand you the knife (hold the knife's blade)?"
    assert said["r2"] == "Use the knife?"
    stock = Reasoner(seed=0).rank(KNIFE_SCENE)
    assert [sentence(c, phrases, stock) for c in stock if c["task"] == "pass"] == \
        ["Hand you the knife?"]
    # two ways that differ in a step's target only say the target
    grasp = {"action": "grasp", "object": "mug", "part": "holdingPart", "target": None}

    def place(rule, target):
        return {"rule": rule, "task": "place", "objects": ["mug"],
                "steps": [grasp, {"action": "placeOn", "object": "mug", "part": None,
                                  "target": target}]}
    shelf = place("r1", {"object": "shelf", "part": "topPart"})
    free = place("r2", {"object": "default", "part": None})
    assert sentence(shelf, phrases, [shelf, free], parts) == \
        "Put the mug down (to the shelf's top part)?"        # no such part: its name in words
    table = place("r3", {"object": "table", "part": "supportingPart"})
    assert sentence(table, phrases, [table, free], parts) == "Put the mug down (to the table's top)?"
    assert sentence(free, phrases, [shelf, free]) == "Put the mug down (to a free place)?"
    assert sentence(free, phrases, [free]) == "Put the mug down?"
    # three ways: each is told from each other one by the first step where they differ, so
    # two ways that share the step that tells them from the third still read apart
    by_blade = {"action": "grasp", "object": "knife", "part": "cuttingPart", "target": None}
    by_handle = {**by_blade, "part": "holdingPart"}

    def hand(rule, *steps):
        return {"rule": rule, "task": "pass", "objects": ["knife"], "steps": list(steps)}
    over = {"action": "handOver", "object": "knife", "part": None, "target": None}
    down = {"action": "placeOn", "object": "knife", "part": None,
            "target": {"object": "table", "part": "supportingPart"}}
    ways = [hand("a", by_handle, over), hand("b", by_handle, down), hand("c", by_blade, over)]
    said = [sentence(w, phrases, ways, parts, actions) for w in ways]
    assert said == ["Hand you the knife (hold the knife's handle, hand over the knife)?",
                    "Hand you the knife (hold the knife's handle, put down the knife)?",
                    "Hand you the knife (hold the knife's blade)?"]
    assert len(set(said)) == 3


def test_speech_is_a_wav_where_espeak_is_installed_and_a_404_where_not(tmp_path):
    speech = Speech()
    assert speech.available, "espeak-ng is not installed: apt-get install -y espeak-ng"
    assert speech.wav("Pour from the bottle into the mug?")[:4] == b"RIFF"
    controller = build_controller(Options(sim=False, profiles=tmp_path,
                                          espeak="no-such-espeak"))
    try:
        with TestClient(build_app(controller), base_url=LOCAL) as c:
            assert c.get("/api/state").json()["speech"] is False
            c.post("/api/point", json={"objects": PAIR})
            assert "espeak-ng" in one_line_error(c.get("/api/speech.wav"), 404)
    finally:
        controller.close()


def test_the_command_prints_the_token_and_refuses_requests_without_it(tmp_path):
    """--host other than 127.0.0.1 (here another loopback address): the token printed at
    start is needed by every request."""
    proc = subprocess.Popen([sys.executable, "-m", "intent", "serve", "--host", "127.0.0.2",
                             "--port", "0", "--profiles", str(tmp_path), "--json"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        start = json.loads(proc.stdout.readline())
        token = start["token"]
        assert token and start["url"].endswith(f"?token={token}")
        base = start["url"].split("/?")[0]
        assert httpx.get(base + "/api/state").status_code == 401
        assert httpx.get(base + "/api/state", headers={"Authorization": "Bearer x"}
                         ).status_code == 403
        assert httpx.get(start["url"]).status_code == 200
        assert httpx.get(base + "/api/state", headers={"Authorization": f"Bearer {token}"}
                         ).json()["user"] == "guest"
    finally:
        proc.terminate()
        proc.wait(timeout=30)


@pytest.mark.parametrize("argv,says", [
    (["--port", "70000"], "--port 70000"),
    (["--user", "a/b"], "user name"),
    (["--sim", "--objects", "bottle+unicorn"], "unicorn"),
])
def test_bad_options_are_one_line_errors(tmp_path, argv, says):
    done = subprocess.run([sys.executable, "-m", "intent", "serve", "--port", "0",
                           "--profiles", str(tmp_path), *argv],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 2
    assert done.stderr.count("\n") == 1 and says in done.stderr
    assert done.stderr.startswith("intent: error:")


def test_not_the_object_takes_it_out_and_ranks_the_rest(client):
    state = client.post("/api/point", json={"objects": PAIR}).json()
    assert state["not_objects"] == []
    state = client.post("/api/not", json={"object": "mug"}).json()
    assert state["selected"] == ["bottle"] and state["not_objects"] == ["mug"]
    assert state["proposal"]["objects"] == ["bottle"]          # the bottle alone, ranked again
    assert "Not the mug" in state["message"]
    error = one_line_error(client.post("/api/not", json={"object": "knife"}), 409)
    assert "'knife' is not selected (selected: bottle)" in error
    one_line_error(client.post("/api/not", json={"thing": "mug"}), 422)
    one_line_error(client.post("/api/not", json={"object": 3}), 422)
    state = client.post("/api/not", json={"object": "bottle"}).json()
    assert state["selected"] == [] and state["proposal"] is None
    assert state["not_objects"] == ["mug", "bottle"]
    # a new selection starts with nothing refused
    state = client.post("/api/point", json={"objects": ["knife"]}).json()
    assert state["not_objects"] == [] and state["selected"] == ["knife"]
    state = client.post("/api/answer", json={"yes": True}).json()
    error = one_line_error(client.post("/api/not", json={"object": "knife"}), 409)
    assert "ended with a yes" in error


class _Table:
    """A simulated table whose perception names the knife until the knife is refused, then
    the mug (what the user clicked): the refusal must reach the perceiver."""
    objects = ("knife", "mug")
    width, height = 320, 240

    def __init__(self):
        self.refused = []

    def point_at(self, x, y, refused=()):
        from intent.harness import chain
        self.refused.append(tuple(refused))
        name = "mug" if "knife" in refused else "knife"
        return chain.Perception({"objects": [{"name": name, "confidence": 0.9}]}, [], [], {}, 0.0)

    def picture(self, *args):
        return None

    def close(self):
        pass


class _World:
    def call(self, fn, *args, **kwargs):
        return fn(*args, **kwargs)

    def submit(self, fn, *args, **kwargs):
        pass

    def stop(self):
        pass


def test_a_click_after_not_the_knife_is_perceived_without_the_knife(tmp_path):
    from intent.harness.serve.state import Controller
    from intent.harness.serve.users import Users

    table = _Table()
    controller = Controller(RuleBase.load(), Users(tmp_path / "profiles"), "ann",
                            table=table, world=_World())
    state = controller.point_at(10, 10)
    assert state["selected"] == ["knife"]
    state = controller.not_object("knife")
    assert state["selected"] == [] and state["not_objects"] == ["knife"]
    state = controller.point_at(10, 10)
    assert state["selected"] == ["mug"] and state["proposal"]["objects"] == ["mug"]
    assert table.refused == [(), ("knife",)]
    controller.point_objects([])                 # start over: nothing refused any more
    controller.point_at(10, 10)
    assert table.refused[-1] == ()
