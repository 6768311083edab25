"""What the confirmation page shows and changes: one :class:`Controller` per server.

The controller owns the user's reasoner, the selection, the proposals one at a time
(:class:`intent.harness.chain.Proposals`), the execution and, in ``--sim``, the simulated
table (through its :class:`~intent.harness.serve.sim.WorldThread`). Every request of the
API becomes one call here.

**One change at a time.** A lock guards the state, and a change takes a *token* under it:
a pointing (perception, the ranking), an answer, a change of user, a reset of the table.
While one holds the token, or while the arm executes, another change is refused with 409
and says why; nothing waits behind a long one and nothing interleaves with it. An answer
may name the proposal it answers (``id``): a double click or a second tab answering a
proposal that is no longer waiting is refused instead of answering the next one. A yes is
learned and saved to the user's profile (:meth:`intent.Reasoner.feedback`, atomic) before
the answer returns, so an acknowledged yes is on disk.

**Snapshots.** After every change the state is published as an immutable snapshot
(:meth:`Controller.state`, the JSON of ``GET /api/state``) with a new ``version``, and
every subscriber (the push channel) is told. Reading never takes the token. Pictures of
the camera view go to a :class:`Frames` store, numbered; a PNG is made when someone asks.
"""
from __future__ import annotations

import sys
import threading
import traceback
from dataclasses import dataclass, field
from typing import Callable, Sequence

from intent.errors import IntentError, SceneError
from intent.harness import chain
from intent.harness.serve.sentence import (read_action_phrases, read_part_phrases,
                                           read_phrases, sentence)
from intent.harness.serve.users import Users


class Refused(IntentError):
    """A request the server will not carry out: an HTTP status and one line saying why."""

    def __init__(self, status: int, message: str):
        super().__init__(message)
        self.status = status


class Frames:
    """The latest picture of the camera view, numbered; its PNG made once, on demand."""

    def __init__(self, on_new: Callable[[int], None]):
        self._lock = threading.Lock()
        self._on_new = on_new
        self.number = 0
        self._rgb = None
        self._png: tuple[int, bytes] | None = None

    def put(self, rgb) -> int:
        with self._lock:
            self.number += 1
            self._rgb = rgb
            number = self.number
        self._on_new(number)
        return number

    def png(self) -> tuple[int, bytes] | None:
        """``(number, PNG bytes)`` of the latest picture, None before the first."""
        from intent.harness.serve.sim import png

        with self._lock:
            number, rgb, cached = self.number, self._rgb, self._png
        if rgb is None:
            return None
        if cached is not None and cached[0] == number:
            return cached
        data = (number, png(rgb))
        with self._lock:
            if self._png is None or self._png[0] < number:
                self._png = data
        return data


@dataclass
class _Round:
    """One selection and its proposals: from the first pointing to an accepted proposal."""

    objects: dict = field(default_factory=dict)        # name -> SPEC §8 scene object, in order
    proposals: chain.Proposals | None = None
    proposal_id: int | None = None                     # the id of proposals.current
    laser: tuple[float, float] | None = None           # where the user last pointed (picture px)
    not_objects: list = field(default_factory=list)    # names the user said were misread


class Controller:
    """The state of one server (see the module docstring).

    ``table`` and ``world`` are the simulated table and its thread (``--sim``), or None.
    """

    def __init__(self, rulebase, users: Users, user: str = "guest", table=None, world=None,
                 speech=None, log: Callable[[str], None] | None = None):
        self.rulebase = rulebase
        self.users = users
        self.table, self.world = table, world
        self.speech = speech
        self.log = log or (lambda line: print(line, file=sys.stderr, flush=True))
        self.phrases = read_phrases(rulebase)
        self.part_phrases = read_part_phrases(rulebase)
        self.action_phrases = read_action_phrases(rulebase)
        self.max_group = max(rulebase.group_sizes or (1,))
        self._lock = threading.RLock()
        self._listeners: list[Callable[[str, dict], None]] = []
        self._token: str | None = None           # the change under way ("looking", ...)
        self._reasoners: dict[str, object] = {}
        self._round = _Round()
        self._ids = 0
        self._execution = {"state": "idle", "steps": [], "total": 0}
        self._message: str | None = None
        self._version = 0
        self._snapshot: dict = {}
        self.frames = Frames(lambda n: self._tell("frame", {"frame": n}))
        self.user = users.check(user)
        self._reasoner(self.user)
        with self._lock:
            self._publish()
        self._draw()

    # --- reading ------------------------------------------------------------------------
    def state(self) -> dict:
        """The latest published snapshot (``GET /api/state``) with the number of the latest
        picture; never waits for a change."""
        return {**self._snapshot, "frame": self.frames.number}

    def subscribe(self, listener: Callable[[str, dict], None]) -> None:
        """``listener(kind, payload)`` on every change: ``("state", snapshot)`` or
        ``("frame", {"frame": n})``, and ``("bye", {})`` when the server stops. It is called
        from the changing thread: keep it short."""
        with self._lock:
            self._listeners.append(listener)

    def unsubscribe(self, listener) -> None:
        with self._lock:
            if listener in self._listeners:
                self._listeners.remove(listener)

    @property
    def reasoner(self):
        return self._reasoners[self.user]

    # --- changes ------------------------------------------------------------------------
    def point_at(self, x: float, y: float) -> dict:
        """The laser dwelling at picture pixel ``(x, y)`` (``--sim``): one more object."""
        table = self._need_table("a click position")
        if not (0 <= x < table.width and 0 <= y < table.height):
            raise Refused(422, f"point ({x:g}, {y:g}) is outside the {table.width}x"
                               f"{table.height} camera view")
        self._take("looking where you pointed")
        try:
            with self._lock:
                if self._round.proposals is not None and self._round.proposals.accepted:
                    self._round = _Round()            # the last round ended with a yes
                    self._execution = {"state": "idle", "steps": [], "total": 0}
                self._round.laser = (float(x), float(y))
                self._message = None
                self._publish()
            self._draw()
            seen = self.world.call(table.point_at, x, y, refused=tuple(self._round.not_objects))
            with self._lock:
                self._add_seen(seen)
        finally:
            self._give_back()
        return self.state()

    def point_objects(self, objects: Sequence) -> dict:
        """The whole selection at once: names (``--sim``: the laser dwells on each in turn,
        through perception) or SPEC §8 scene objects (without ``--sim``: taken as they are).
        An empty list clears the selection."""
        if not isinstance(objects, (list, tuple)):
            raise Refused(422, "'objects' must be a list")
        if self.table is not None:
            names = self._sim_names(objects)
        else:
            names = None
            from intent.scene import Scene

            scene = {"objects": [o if isinstance(o, dict) else {"name": o} for o in objects]}
            try:
                if objects:
                    Scene.from_dict(scene, self.rulebase)   # checked before anything changes
            except SceneError as exc:
                raise Refused(422, str(exc).splitlines()[0]) from None
        self._take("looking where you pointed")
        try:
            seen = self.world.call(self.table.point_at_objects, names) \
                if names else None
            with self._lock:
                self._round = _Round()
                self._execution = {"state": "idle", "steps": [], "total": 0}
                self._message = None
                if seen is not None:
                    self._add_seen(seen)
                elif names is None and objects:
                    for obj in scene["objects"]:
                        self._round.objects[obj["name"]] = obj
                    self._rank()
                else:
                    self._publish()
        finally:
            self._give_back()
        return self.state()

    def answer(self, yes: bool, proposal_id: int | None = None) -> dict:
        """The user's yes or no to the proposal waiting (``proposal_id``: the one meant)."""
        with self._lock:
            self._check_free()
            proposals = self._round.proposals
            current = proposals.current if proposals is not None else None
            if current is None:
                raise Refused(409, "nothing is proposed: point at an object first")
            if proposal_id is not None and proposal_id != self._round.proposal_id:
                raise Refused(409, f"proposal {proposal_id} is not the one waiting "
                                   f"(proposal {self._round.proposal_id} is)")
            try:
                proposals.answer(bool(yes))
            except IntentError as exc:
                # The yes could not be saved (the profile is locked or was spoiled by another
                # program): it is not taken, the proposal still waits, the user may answer again.
                del proposals.answers[-1]
                proposals.accepted = proposals.learned = None
                raise Refused(409, f"the yes was not saved: {str(exc).splitlines()[0]}") from None
            if yes:
                self._round.proposal_id = None
                self._message = None
                if self.table is not None:
                    self._start_execution(proposals.accepted)
            else:
                self._next_id()
                if proposals.current is None:
                    self._message = "No more proposals for this selection: point again."
            self._publish()
        self._draw()
        return self.state()

    def not_object(self, name: str) -> dict:
        """The user's "not the <name>": perception named an object the user did not point at.
        It leaves the selection (the rest is ranked again) and, until the selection ends,
        the next pointings never name it: their perceiver refuses it
        (:func:`intent.harness.chain.new_perceiver`), so the object really pointed at is
        named by its next most likely class."""
        if not isinstance(name, str) or not name:
            raise Refused(422, f"'object' must be the name of a selected object, got {name!r}")
        with self._lock:
            self._check_free()
            if self._round.proposals is not None and self._round.proposals.accepted:
                raise Refused(409, "the selection ended with a yes: point at an object first")
            if name not in self._round.objects:
                selected = ", ".join(self._round.objects) or "nothing"
                raise Refused(409, f"{name!r} is not selected (selected: {selected})")
            del self._round.objects[name]
            self._round.not_objects.append(name)
            self._message = f"Not the {name}: point again."
            if self._round.objects:
                self._rank()
            else:
                self._round.proposals = self._round.proposal_id = None
                self._publish()
        self._draw()
        return self.state()

    def choose_user(self, name: str) -> dict:
        """Switch to user ``name`` (a new profile is created); the selection is re-ranked
        with that user's habits."""
        name = self.users.check(name)
        with self._lock:
            self._check_free()
            self._reasoner(name)
            self.user = name
            self._message = None
            if self._round.objects and not (self._round.proposals is not None
                                            and self._round.proposals.accepted):
                self._rank()
            else:
                self._publish()
        self._draw()
        return self.state()

    def reset_table(self) -> dict:
        """The simulated table as built, a new selection (``--sim``)."""
        table = self._need_table("a reset of the table")
        self._take("setting the table again")
        try:
            self.world.call(table.reset)
            with self._lock:
                self._round = _Round()
                self._execution = {"state": "idle", "steps": [], "total": 0}
                self._message = None
        finally:
            self._give_back()
        return self.state()

    def spoken(self) -> bytes:
        """The WAV of the current proposal's sentence."""
        proposal = self.state()["proposal"]
        if proposal is None:
            raise Refused(409, "nothing is proposed: nothing to say")
        if self.speech is None or not self.speech.available:
            raise Refused(404, "speech: espeak-ng is not installed here "
                               "(apt-get install espeak-ng)")
        return self.speech.wav(proposal["sentence"])

    def shutdown(self) -> None:
        """The server is stopping: every push channel is told to end (``("bye", {})``)."""
        self._tell("bye", {})

    def close(self) -> None:
        if self.world is not None:
            self.world.call(self.table.close)
            self.world.stop()

    # --- the token ----------------------------------------------------------------------
    def _check_free(self) -> None:
        if self._execution["state"] == "running":
            raise Refused(409, "busy: the arm is executing the accepted proposal")
        if self._token is not None:
            raise Refused(409, f"busy: {self._token}")

    def _take(self, what: str) -> None:
        with self._lock:
            self._check_free()
            self._token = what
            self._publish()

    def _give_back(self) -> None:
        with self._lock:
            self._token = None
            self._publish()
        self._draw()

    # --- helpers (under the lock) -------------------------------------------------------
    def _need_table(self, what: str):
        if self.table is None:
            raise Refused(422, f"{what} needs the simulated table: start with --sim")
        return self.table

    def _sim_names(self, objects) -> list[str]:
        names = []
        for k, name in enumerate(objects):
            if not isinstance(name, str):
                raise Refused(422, f"objects[{k}]: with --sim an object is named by its name "
                                   f"(a string), got {type(name).__name__}")
            if name not in self.rulebase.objects:
                raise Refused(422, f"objects[{k}]: {name!r} is not an object of the rule base "
                                   f"(have {', '.join(self.rulebase.objects)})")
            if name not in self.table.objects:
                raise Refused(422, f"objects[{k}]: {name!r} is not on the table "
                                   f"(have {', '.join(self.table.objects)})")
            if name in names:
                raise Refused(422, f"objects[{k}]: {name!r} named twice")
            names.append(name)
        return names

    def _add_seen(self, seen: chain.Perception) -> None:
        """Add what perception selected to the selection and rank it."""
        found = [o for o in seen.scene["objects"] if o["name"] not in self._round.objects]
        if not seen.scene["objects"]:
            self._message = "The robot saw no object where you pointed."
        elif not found:
            self._message = f"Already selected: {', '.join(o['name'] for o in seen.scene['objects'])}."
        for obj in found:
            if len(self._round.objects) >= self.max_group:
                self._round.objects = {}            # a new selection begins with this object
                self._message = f"A new selection, starting with the {obj['name']}."
            self._round.objects[obj["name"]] = obj
        if found:
            self._rank()
        else:
            self._publish()

    def _rank(self) -> None:
        scene = {"objects": list(self._round.objects.values())}
        try:
            self._round.proposals = chain.Proposals.rank(self.reasoner, scene)
        except IntentError as exc:
            self._round.proposals = None
            self._message = f"No proposal: {str(exc).splitlines()[0]}"
        else:
            self._next_id()
            if self._round.proposals.current is None:
                self._message = "Nothing to propose for this selection."
        self._publish()

    def _next_id(self) -> None:
        proposals = self._round.proposals
        if proposals is not None and proposals.current is not None:
            self._ids += 1
            self._round.proposal_id = self._ids
        else:
            self._round.proposal_id = None

    def _reasoner(self, name: str):
        if name not in self._reasoners:
            from intent.reasoner import Reasoner
            try:
                self._reasoners[name] = Reasoner(self.rulebase, profile=self.users.path(name))
            except IntentError as exc:
                raise Refused(422, str(exc).splitlines()[0]) from None
        return self._reasoners[name]

    # --- execution ----------------------------------------------------------------------
    def _start_execution(self, accepted: dict) -> None:
        steps = list(accepted["steps"])
        self._execution = {"state": "running", "steps": [], "total": len(steps)}
        self.world.submit(self._execute, steps)

    def _execute(self, steps: list[dict]) -> None:
        """On the world thread: the steps one by one, the state told after each."""
        def on_step(i, step, result):
            with self._lock:
                self._execution["steps"].append(dict(result))
                self._publish()

        from perception.errors import PerceptionError
        from robot.errors import RobotError

        try:
            results = self.table.execute(steps, on_step, self.frames.put)
        except (IntentError, PerceptionError, RobotError) as exc:
            results = [{"action": steps[0]["action"] if steps else "", "success": False,
                        "reason": str(exc).splitlines()[0]}]
        except Exception as exc:          # a bug: say so on the page, keep serving
            self.log("".join(traceback.format_exception(exc)).rstrip())
            results = [{"action": "", "success": False,
                        "reason": f"internal error: {type(exc).__name__}: {exc}"}]
        with self._lock:
            ok = bool(results) and all(r["success"] for r in results)
            self._execution = {"state": "done" if ok else "failed",
                               "steps": [dict(r) for r in results], "total": len(steps)}
            self._publish()
        self._draw()

    # --- publishing ---------------------------------------------------------------------
    def _publish(self) -> None:
        """A new snapshot of the state, told to every subscriber (call under the lock)."""
        self._version += 1
        r = self._round
        proposals = r.proposals
        current = proposals.current if proposals is not None else None
        self._snapshot = {
            "version": self._version,
            "sim": self.table is not None,
            "user": self.user,
            "users": sorted(set(self.users.names()) | {self.user}),
            "selected": list(r.objects),
            "not_objects": list(r.not_objects),
            "scene": {"objects": [dict(o) for o in r.objects.values()]},
            "proposal": None if current is None else self._proposal(current, r.proposal_id),
            "refused": [] if proposals is None else
            [self._proposal(c) for c in proposals.refused],
            "accepted": None if proposals is None or proposals.accepted is None
            else self._proposal(proposals.accepted),
            "learned": None if proposals is None or proposals.learned is None else
            {k: proposals.learned[k] for k in ("group", "task", "saved")},
            "unsure": None if proposals is None else bool(proposals.unsure),
            "execution": {"state": self._execution["state"],
                          "steps": [dict(s) for s in self._execution["steps"]],
                          "total": self._execution["total"]},
            "busy": self._token,
            "message": self._message,
            "frame": self.frames.number,
            "camera": None if self.table is None else
            {"width": self.table.width, "height": self.table.height},
            "speech": self.speech is not None and self.speech.available,
        }
        self._tell("state", self._snapshot)

    def _proposal(self, cand: dict, proposal_id: int | None = None) -> dict:
        proposals = self._round.proposals
        out = {"id": proposal_id, "rank": cand["rank"],
               "of": len(proposals.candidates) if proposals is not None else None,
               "task": cand["task"], "rule": cand["rule"], "objects": list(cand["objects"]),
               "steps": [dict(s) for s in cand["steps"]],
               "interval": [cand["bel"], cand["pl"]], "mu": cand["mu"],
               "sentence": sentence(cand, self.phrases,
                                    proposals.candidates if proposals is not None else (),
                                    self.part_phrases, self.action_phrases),
               "parts": _parts(cand["steps"])}
        return out

    def _tell(self, kind: str, payload: dict) -> None:
        for listener in list(self._listeners):
            try:
                listener(kind, payload)
            except Exception as exc:      # a broken subscriber must not break a change
                self.log(f"serve: a subscriber failed: {type(exc).__name__}: {exc}")

    def _draw(self) -> None:
        """A new picture of the view for the state as it is (``--sim``; on the world thread,
        not waited for): the selection outlined, the waiting proposal's parts striped."""
        if self.table is None:
            return
        with self._lock:
            if self._execution["state"] == "running":
                return                            # the execution films itself
            snapshot = self._snapshot
            laser = self._round.laser if self._token is not None or not snapshot["selected"] \
                else None
            outline = tuple(snapshot["selected"])
            proposal = snapshot["proposal"]
            parts = tuple(tuple(p) for p in proposal["parts"]) if proposal else ()
        table = self.table
        self.world.submit(lambda: self.frames.put(table.picture(outline, parts, laser)))


def _parts(steps: Sequence[dict]) -> list[list[str]]:
    """The ``[object, part]`` pairs the steps act on (their own parts and their targets')."""
    out = []
    for s in steps:
        pairs = [(s["object"], s.get("part"))]
        if s.get("target"):
            pairs.append((s["target"]["object"], s["target"].get("part")))
        for obj, part in pairs:
            if part and [obj, part] not in out:
                out.append([obj, part])
    return out


__all__ = ["Controller", "Frames", "Refused"]
