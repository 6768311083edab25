"""The trial set-ups of ``intent robot-eval``, read from ``robot/assets/eval_trials.json``.

Which (object, part) grasp, push and press are tried on comes from the rule base's OA
relations (the harness passes those atoms in), and the whole-task rows and their sequences
from its fusion rules and ``robot/assets/pair_rows.csv``. The file holds the set-up of the
trials that need more than one part: what placeOn puts where, and which tool acts on which
target with how much liquid in the world. They name objects and parts, so they are data
beside the assets, not Python code; this module only reads and checks them.

The file is one JSON object:

* ``place_on``: a list of ``{"object", "part", "destination", "destination_part"}`` — the
  object grasped by its part and placed on the destination's part; destination
  ``"default"`` is the robot's own free place on the table, which names no part
  (``null``).
* ``tool_grasp_part``: the part each tool-use trial grasps its tool by first.
* ``tool_use``: ``{action: [{"tool", "part", "target", "drops"}]}`` — the tool acting with
  its part (``null``: the tool as a whole) on the target ``{"object", "part"}`` (``null``:
  the robot's free place on the table), in a world with ``drops`` of liquid
  ``{container: n}`` built in.

:func:`trials` reads a file once and returns :class:`Trials`; a malformed file is a
:class:`robot.errors.RobotError` naming the file and the entry or field.
"""
from __future__ import annotations

import functools
import json
from pathlib import Path
from typing import NamedTuple

from robot import actions as A
from robot.errors import RobotError

EVAL_TRIALS = Path(__file__).resolve().parent / "assets" / "eval_trials.json"

_PLACE_ON_KEYS = ("object", "part", "destination", "destination_part")
_TOOL_USE_KEYS = ("tool", "part", "target", "drops")
_TARGET_KEYS = ("object", "part")

PlaceOn = tuple[str, str, str, "str | None"]
ToolUse = tuple[str, "str | None", "tuple[str, str | None] | None", dict[str, int]]


class Trials(NamedTuple):
    """The set-ups as :mod:`robot.evaluate` runs them."""
    place_on: tuple[PlaceOn, ...]         # (object, part, destination, destination part)
    tool_grasp_part: str
    tool_use: dict[str, tuple[ToolUse, ...]]  # action: (tool, part, target, {container: drops})


class _Bad(Exception):
    """A problem at ``where`` (a field path such as ``tool_use.pourWith[0].drops``)."""

    def __init__(self, where: str, problem: str):
        super().__init__(f"{where}: {problem}" if where else problem)


def trials(path: Path | str | None = None) -> Trials:
    """The set-ups of ``path`` (default :data:`EVAL_TRIALS`), read once per file."""
    return _load(Path(path) if path is not None else EVAL_TRIALS)


@functools.lru_cache(maxsize=None)
def _load(path: Path) -> Trials:
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise RobotError(f"{path}: cannot read the trials file ({exc.strerror})") from None
    try:
        data = json.loads(text, object_pairs_hook=_no_duplicates)
    except json.JSONDecodeError as exc:
        raise RobotError(f"{path}:{exc.lineno}:{exc.colno}: malformed JSON ({exc.msg})") from None
    except _Bad as exc:
        raise RobotError(f"{path}: {exc}") from None
    try:
        return _trials(data)
    except _Bad as exc:
        raise RobotError(f"{path}: {exc}") from None


def _no_duplicates(pairs):
    out = {}
    for key, value in pairs:
        if key in out:
            raise _Bad("", f"duplicate key {key!r}")
        out[key] = value
    return out


def _trials(data) -> Trials:
    _fields(data, "", ("place_on", "tool_grasp_part", "tool_use"))
    place_on = tuple(_place_on(entry, f"place_on[{i}]")
                     for i, entry in enumerate(_entries(data["place_on"], "place_on")))
    grasp_part = _name(data["tool_grasp_part"], "tool_grasp_part")
    actions = data["tool_use"]
    if not isinstance(actions, dict):
        raise _Bad("tool_use", f"expected an object {{action: [trials]}}, got {_shown(actions)}")
    tool_use = {}
    for action, entries in actions.items():
        where = f"tool_use.{action}"
        if action not in A.TOOL_USE:
            raise _Bad(where, f"unknown tool-use action (expected one of {', '.join(A.TOOL_USE)})")
        tool_use[action] = tuple(_tool_use(entry, f"{where}[{i}]")
                                 for i, entry in enumerate(_entries(entries, where)))
    return Trials(place_on, grasp_part, tool_use)


def _place_on(entry, where: str) -> PlaceOn:
    _fields(entry, where, _PLACE_ON_KEYS)
    return (_name(entry["object"], f"{where}.object"),
            _name(entry["part"], f"{where}.part"),
            _name(entry["destination"], f"{where}.destination"),
            _name(entry["destination_part"], f"{where}.destination_part", optional=True))


def _tool_use(entry, where: str) -> ToolUse:
    _fields(entry, where, _TOOL_USE_KEYS)
    tool = _name(entry["tool"], f"{where}.tool")
    part = _name(entry["part"], f"{where}.part", optional=True)
    target = entry["target"]
    if target is not None:
        _fields(target, f"{where}.target", _TARGET_KEYS, what="an object {object, part} or null")
        target = (_name(target["object"], f"{where}.target.object"),
                  _name(target["part"], f"{where}.target.part", optional=True))
    drops = entry["drops"]
    if not isinstance(drops, dict):
        raise _Bad(f"{where}.drops",
                   f"expected an object {{container: drops}}, got {_shown(drops)}")
    for container, n in drops.items():
        _name(container, f"{where}.drops")
        if isinstance(n, bool) or not isinstance(n, int) or n < 0:
            raise _Bad(f"{where}.drops.{container}",
                       f"expected a non-negative whole number of drops, got {_shown(n)}")
    return (tool, part, target, dict(drops))


def _entries(value, where: str) -> list:
    if not isinstance(value, list) or not value:
        raise _Bad(where, f"expected a non-empty list of trials, got {_shown(value)}")
    return value


def _fields(value, where: str, keys: tuple[str, ...], what: str = "") -> None:
    """``value`` is an object with exactly ``keys``."""
    if not isinstance(value, dict):
        what = what or f"an object with the keys {', '.join(keys)}"
        raise _Bad(where, f"expected {what}, got {_shown(value)}")
    missing = [k for k in keys if k not in value]
    if missing:
        raise _Bad(where, f"missing key {missing[0]!r} (expected {', '.join(keys)})")
    extra = [k for k in value if k not in keys]
    if extra:
        raise _Bad(where, f"unknown key {extra[0]!r} (expected {', '.join(keys)})")


def _name(value, where: str, optional: bool = False) -> str | None:
    if value is None and optional:
        return None
    if not isinstance(value, str) or not value.strip():
        wanted = "a non-empty name or null" if optional else "a non-empty name"
        raise _Bad(where, f"expected {wanted}, got {_shown(value)}")
    return value


def _shown(value) -> str:
    """``value`` as JSON, cut short so the message stays one readable line."""
    text = json.dumps(value)
    return text if len(text) <= 60 else text[:57] + "..."
