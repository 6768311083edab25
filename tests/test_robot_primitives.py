"""The primitives and their success checks, on seeded random placements (SPEC §10)."""
import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

from robot import control as C  # noqa: E402
from robot import primitives as P  # noqa: E402
from robot import world as W  # noqa: E402


def prims(objects, seed, **kw):
    return P.Primitives(C.Arm(W.build_world(objects=objects, seed=seed, **kw)))


def body_z(p, obj):
    return float(p.data.xpos[p.world.object_body(obj)][2])


@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("part", ["holdingPart", "cuttingPart"])
def test_grasp_holds_the_knife_by_the_named_part_with_friction_only(part, seed):
    p = prims(("knife",), seed)
    assert p.model.neq == 0                       # no weld or any equality constraint exists
    z0 = body_z(p, "knife")
    result = p.grasp("knife", part)
    assert result.success, result.reason
    assert p.held == ("knife", part)
    assert p.arm.fingers_touching(p.world.part_geoms("knife", part)) >= 2
    assert body_z(p, "knife") - z0 >= 0.09
    other = "cuttingPart" if part == "holdingPart" else "holdingPart"
    assert p.arm.fingers_touching(p.world.part_geoms("knife", other)) == 0


@pytest.mark.parametrize("obj,part", [("mug", "holdingPart"), ("mug", "containingPart"),
                                      ("remote", "holdingPart"), ("can", "containingPart")])
def test_grasp_other_objects(obj, part):
    p = prims((obj,), 4)
    result = p.grasp(obj, part)
    assert result.success, result.reason
    assert result.details["slip"] < P.SLIP_LIMIT


def test_a_part_covered_from_above_is_grasped_from_the_side():
    p = prims(("bottle",), 0)
    result = p.grasp("bottle", "containingPart")
    assert result.success, result.reason
    approach = -p.arm.tcp_pose()[1][:, 2]               # the hand's approach axis
    assert approach[2] > -0.8                           # not straight down onto the neck
    assert p.arm.fingers_touching(p.world.part_geoms("bottle", "holdingPart")) == 0


def test_a_wrong_part_is_never_grasped_instead(monkeypatch):
    """Aim the hand at the blade while the step asks for the handle: the grasp must notice
    that the fingers are not on the handle, let go, and say what they touched."""
    p = prims(("knife",), 0)
    blade = p._geometry("knife", "cuttingPart")
    aim_at_blade = p._grasp_placement

    def misaimed(obj, part, geo, axis, centre, z):
        return aim_at_blade(obj, "cuttingPart", blade, blade.axis, blade.centre.copy(), z)
    monkeypatch.setattr(p, "_grasp_placement", misaimed)
    z0 = body_z(p, "knife")
    result = p.grasp("knife", "holdingPart")
    assert not result.success
    assert "holdingPart" in result.reason and "cuttingPart(knife)" in result.reason
    assert p.held is None
    assert abs(body_z(p, "knife") - z0) < 0.01                 # it was not lifted
    assert p.arm.fingers_touching(p.world.part_geoms("knife")) == 0


def test_unreachable_grasp_is_reported_without_moving():
    p = prims(("cup",), 0, placements={"cup": (0.80, 0.44, 0.0)})   # far corner of the table
    q0 = p.arm.q.copy()
    result = p.grasp("cup", "containingPart")
    assert not result.success and "unreachable" in result.reason
    assert p.arm.sim_time == 0.0 and np.array_equal(p.arm.q, q0)


@pytest.mark.parametrize("obj,part,seed", [("remote", "holdingPart", 0),
                                           ("mug", "containingPart", 1),
                                           ("knife", "holdingPart", 2),
                                           ("chair", "supportingPart", 0)])
def test_push_moves_the_object_by_the_part(obj, part, seed):
    p = prims((obj,), seed)
    result = p.push(obj, part)
    assert result.success, result.reason
    assert result.details["moved"] >= P.PUSH_FRACTION * P.PUSH_DISTANCE
    assert result.details["sideways"] < P.PUSH_SIDEWAYS


@pytest.mark.parametrize("obj,seed", [("remote", 0), ("switch", 1)])
def test_press_travels_the_button_and_it_springs_back(obj, seed):
    p = prims((obj,), seed)
    result = p.press(obj, "buttonPart")
    assert result.success, result.reason
    assert result.details["travel"] >= P.PRESS_FRACTION
    assert result.details["returned_to"] < P.PRESS_RETURN


def test_place_needs_something_in_the_hand_then_rests_it_on_the_target():
    p = prims(("knife", "table"), 3)
    empty = p.place_on(("table", "supportingPart"))
    assert not empty.success and "nothing in the hand" in empty.reason
    assert p.grasp("knife", "holdingPart").success
    result = p.place_on(("table", "supportingPart"))
    assert result.success, result.reason
    assert p.held is None and result.details["moved"] < P.REST_LIMIT


def test_place_on_the_chair_seat():
    p = prims(("toothbrush", "chair"), 0)
    assert p.grasp("toothbrush", "holdingPart").success
    result = p.place_on(("chair", "supportingPart"))
    assert result.success, result.reason
    assert body_z(p, "toothbrush") < W.TABLE_TOP_Z - 0.1       # down on the seat, not the table


def test_hand_over_turns_the_knife_handle_to_the_user():
    p = prims(("knife",), 1)
    assert p.grasp("knife", "cuttingPart").success
    result = p.hand_over()
    assert result.success, result.reason
    assert result.details["facing"] > 0.7
    assert np.linalg.norm(p.arm.tcp_pose()[0] - P.HANDOVER_POS) < 0.03
