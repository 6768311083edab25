"""The robot-eval trial set-ups of ``robot/assets/eval_trials.json`` and their reader."""
import json

import pytest

from robot import eval_config
from robot.errors import RobotError

def test_every_shipped_set_up_names_what_the_world_can_stage():
    """Each object, part and container of the shipped file is one of the world's assets;
    the shapes are the ones the evaluation unpacks."""
    from robot.actions import TOOL_USE
    from robot.world import available_objects
    assets = available_objects()
    trials = eval_config.trials()

    def known(obj, part):
        assert obj in assets, obj
        assert part is None or part in assets[obj].parts, (obj, part)

    assert trials.place_on and set(trials.tool_use) <= set(TOOL_USE)
    for obj, part, dest, dest_part in trials.place_on:
        known(obj, part)
        if dest != "default":
            known(dest, dest_part)
        else:
            assert dest_part is None
    for entries in trials.tool_use.values():
        assert type(entries) is tuple and entries
        for tool, part, target, drops in entries:
            known(tool, part)
            known(tool, trials.tool_grasp_part)
            assert target is None or type(target) is tuple
            if target is not None:
                known(*target)
            assert type(drops) is dict
            for container, n in drops.items():
                assert container in {tool, *(target or ())[:1]} and n > 0


def test_the_file_is_read_once():
    assert eval_config.trials() is eval_config.trials()
    assert eval_config.trials(eval_config.EVAL_TRIALS) is eval_config.trials()


def shipped() -> dict:
    return json.loads(eval_config.EVAL_TRIALS.read_text())


def _missing_key(data):
    del data["place_on"][2]["destination"]


def _wrong_type(data):
    data["tool_use"]["cutWith"][1]["tool"] = 7


def _negative_drops(data):
    data["tool_use"]["pourWith"][0]["drops"]["bottle"] = -1


def _fractional_drops(data):
    data["tool_use"]["scoopWith"][2]["drops"]["bowl"] = 2.5


def _text_drops(data):
    data["tool_use"]["pourWith"][1]["drops"]["mug"] = "12"


def _boolean_drops(data):
    data["tool_use"]["pourWith"][1]["drops"]["mug"] = True


def _target_not_an_object(data):
    data["tool_use"]["insertInTo"][0]["target"] = ["mug", "containingPart"]


def _unknown_key(data):
    data["place_on"][0]["destinaton_part"] = None


def _unknown_action(data):
    data["tool_use"]["pourwith"] = data["tool_use"].pop("pourWith")


def _missing_top_level(data):
    del data["tool_grasp_part"]


# case: (edit of the parsed file, what the one-line message must contain)
CASES = {
    "missing key": (_missing_key, "place_on[2]: missing key 'destination'"),
    "wrong type": (_wrong_type, "tool_use.cutWith[1].tool: expected a non-empty name, got 7"),
    "negative drop count": (_negative_drops, "tool_use.pourWith[0].drops.bottle: expected a "
                                             "non-negative whole number of drops, got -1"),
    "fractional drop count": (_fractional_drops, "tool_use.scoopWith[2].drops.bowl: expected a "
                                                 "non-negative whole number of drops, got 2.5"),
    "drop count as text": (_text_drops, "tool_use.pourWith[1].drops.mug: expected a "
                                        "non-negative whole number of drops, got \"12\""),
    "drop count as a boolean": (_boolean_drops, "tool_use.pourWith[1].drops.mug: expected a "
                                                "non-negative whole number of drops, got true"),
    "target not an object": (_target_not_an_object, "tool_use.insertInTo[0].target: expected "
                                                    "an object {object, part} or null"),
    "unknown key": (_unknown_key, "place_on[0]: unknown key 'destinaton_part'"),
    "unknown action": (_unknown_action, "tool_use.pourwith: unknown tool-use action"),
    "missing top-level key": (_missing_top_level, "missing key 'tool_grasp_part'"),
}


def one_line_error(path) -> str:
    with pytest.raises(RobotError) as err:
        eval_config.trials(path)
    message = str(err.value)
    assert "\n" not in message
    assert message.startswith(f"{path}")
    return message


@pytest.mark.parametrize("case", sorted(CASES))
def test_a_bad_entry_is_one_line_naming_the_file_and_the_field(tmp_path, case):
    edit, expected = CASES[case]
    data = shipped()
    edit(data)
    path = tmp_path / "eval_trials.json"
    path.write_text(json.dumps(data, indent=1))
    message = one_line_error(path)
    assert message.startswith(f"{path}: ")
    assert expected in message


def test_malformed_json_names_the_file_line_and_column(tmp_path):
    path = tmp_path / "eval_trials.json"
    text = eval_config.EVAL_TRIALS.read_text()
    line = text.splitlines().index('  "tool_grasp_part": "holdingPart",') + 1
    path.write_text(text.replace('"tool_grasp_part": "holdingPart",',
                                 '"tool_grasp_part" "holdingPart",'))
    message = one_line_error(path)
    assert message.startswith(f"{path}:{line}:")
    assert "malformed JSON" in message


def test_a_duplicate_key_is_named(tmp_path):
    path = tmp_path / "eval_trials.json"
    text = eval_config.EVAL_TRIALS.read_text()
    path.write_text(text.replace('"cutWith": [', '"pourWith": [', 1))
    assert "duplicate key 'pourWith'" in one_line_error(path)


def test_a_missing_file_is_named(tmp_path):
    path = tmp_path / "missing.json"
    assert "cannot read the trials file" in one_line_error(path)
