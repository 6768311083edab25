"""The primitives, judged on the simulation state the test reads itself (object poses,
contacts, joints), on seeded random placements (SPEC §10)."""
import math

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

from robot import contacts  # noqa: E402
from robot import control as C  # noqa: E402
from robot import grasp as G  # noqa: E402
from robot import hand_over as H  # noqa: E402
from robot import liquid as L  # noqa: E402
from robot import place as PL  # noqa: E402
from robot import press as PR  # noqa: E402
from robot import primitives as P  # noqa: E402
from robot import push as PU  # noqa: E402
from robot import world as W  # noqa: E402


def prims(objects, seed, **kw):
    return P.Primitives(C.Arm(W.build_world(objects=objects, seed=seed, **kw)))


def body_z(p, obj):
    return float(p.world.object_pose(obj)[0][2])


def in_hand(p, obj):
    """The object's position in the TCP frame (the test's own reading of the state)."""
    pos, rot = p.arm.tcp_pose()
    return rot.T @ (p.world.object_pose(obj)[0] - pos)


def tilt_deg(r0, r1):
    return math.degrees(math.acos(float(np.clip(r1[:, 2] @ r0[:, 2], -1, 1))))


@pytest.mark.parametrize("seed", [0, 2])
@pytest.mark.parametrize("part", ["holdingPart", "cuttingPart"])
def test_grasp_holds_the_knife_by_the_named_part_with_friction_only(part, seed):
    p = prims(("knife",), seed)
    assert p.model.neq == 0                       # no weld or any equality constraint exists
    z0 = body_z(p, "knife")
    result = G.grasp(p, "knife", part)
    assert result.success, result.reason
    assert p.held == ("knife", part)
    assert p.arm.fingers_touching(p.world.part_geoms("knife", part)) >= 2
    other = "cuttingPart" if part == "holdingPart" else "holdingPart"
    assert p.arm.fingers_touching(p.world.part_geoms("knife", other)) == 0
    assert body_z(p, "knife") - z0 >= 0.09                 # off the table, in the hand
    assert not contacts.touching(p.data, p.world.part_geoms("knife"), [p.world.table_geom])
    rel = in_hand(p, "knife")
    p.arm.wait(0.5)
    assert np.linalg.norm(in_hand(p, "knife") - rel) < 0.003   # held still, not slipping


@pytest.mark.parametrize("obj,part", [("mug", "holdingPart"), ("can", "containingPart"),
                                      ("bowl", "containingPart")])
def test_grasp_other_objects_lifts_them_clear_of_the_table(obj, part):
    p = prims((obj,), 4)
    z0 = body_z(p, obj)
    result = G.grasp(p, obj, part)
    assert result.success, result.reason
    assert body_z(p, obj) - z0 >= 0.09
    assert p.arm.fingers_touching(p.world.part_geoms(obj, part)) >= 2
    assert not contacts.touching(p.data, p.world.body_geoms(obj), [p.world.table_geom])


def test_a_bowl_whose_wall_faces_the_arm_square_on_is_held_without_slipping():
    # The bowl straight in front of the base, unturned: its radial axis (the hand's axis
    # for a round part) runs along the normal of the wall segment facing the arm, where
    # closing the hand turned the bowl out of the fingers.
    p = prims(("bowl",), 0, placements={"bowl": (0.45, 0.0, 0.0)})
    walls = [g for g in p.world.part_geoms("bowl", "containingPart")
             if np.linalg.norm(p.data.geom_xpos[g][:2] - [0.45, 0.0]) > 0.01]
    normals = sorted(math.degrees(math.atan2(*(p.data.geom_xpos[g][:2] - [0.45, 0.0])[::-1]))
                     % 360 for g in walls)
    assert min(normals) == pytest.approx(0.0, abs=1e-6)       # a face normal on the axis
    result = G.grasp(p, "bowl", "containingPart")
    assert result.success, result.reason
    rel = in_hand(p, "bowl")
    p.arm.wait(1.0)
    assert np.linalg.norm(in_hand(p, "bowl") - rel) < G.SLIP_LIMIT
    # the hand's axis lies halfway between two neighbouring faces' normals
    x = p.arm.tcp_pose()[1][:, 0]
    step = 360 / len(walls)
    assert math.degrees(math.atan2(x[1], x[0])) % step == pytest.approx(step / 2, abs=2.0)


@pytest.mark.parametrize("pin", [(0.40, 0.20, 2.6), (0.30, 0.20, 0.6)])
def test_a_hammer_held_by_its_head_closes_over_the_handle_and_rises_level(pin):
    # The handle stands 2.4 cm high against the 4 cm head, at its middle: fingers that
    # close beside it land on it, or, shifted along the head to miss it, leave one finger
    # off the head's end, and the hammer turned 15-20° in the lift (at the first pin).
    p = prims(("hammer",), 0, placements={"hammer": pin})
    head = p.world.part_geoms("hammer", "poundingPart")
    handle = p.world.part_geoms("hammer", "holdingPart")
    handle_top = max(p.data.geom_xpos[g][2] + p.model.geom_size[g][2] for g in handle)
    com0 = p.data.subtree_com[p.world.object_body("hammer")].copy()
    r0 = p.world.object_pose("hammer")[1]
    result = G.grasp(p, "hammer", "poundingPart")
    assert result.success, result.reason
    assert p.arm.fingers_touching(head) == 3
    assert p.arm.fingers_touching(handle) == 0
    assert p.arm.tcp_pose()[0][2] - W.FINGER_REACH_BELOW > handle_top     # tips over it
    assert tilt_deg(r0, p.world.object_pose("hammer")[1]) < 5.0
    risen = p.data.subtree_com[p.world.object_body("hammer")][2] - com0[2]
    assert risen >= G.LIFT_FRACTION * G.LIFT


def test_a_mug_handle_turned_to_the_arm_near_its_base_is_taken_from_the_side():
    # Pinned as on e2e trial 7109: the handle 19 cm in front of the base, where no hand
    # pointing down reaches it. From the side, the open hand clear of the mug's body.
    p = prims(("mug",), 0, placements={"mug": (0.256, -0.019, 2.39)})
    handle = p.world.part_geoms("mug", "holdingPart")
    body = p.world.part_geoms("mug", "containingPart")
    result = G.grasp(p, "mug", "holdingPart")
    assert result.success, result.reason
    assert p.arm.fingers_touching(handle) >= 2
    assert p.arm.fingers_touching(body) == 0
    assert p.arm.tcp_pose()[1][:, 2][2] > -0.9          # the hand does not point down
    assert result.details["risen"] >= G.LIFT_FRACTION * G.LIFT


def test_a_grasp_whose_open_hand_would_meet_another_object_takes_another_yaw(monkeypatch):
    p = prims(("can", "cup"), 0, placements={"can": (0.45, 0.0, 0.0), "cup": (0.45, 0.2, 0.0)})
    cup, can = set(p.world.body_geoms("cup")), set(p.world.body_geoms("can"))
    seen = []
    real = p.arm.collisions

    def collisions(q, ignore=()):
        if not can <= set(ignore):         # not the check of the open hand at a grasp pose
            return real(q, ignore)
        # The open hand at the first grasp pose tried stands in the cup (as if it were
        # there); every later one is judged for real.
        seen.append(np.array(q))
        return set(cup) if len(seen) == 1 else real(q, ignore)
    monkeypatch.setattr(p.arm, "collisions", collisions)
    result = G.grasp(p, "can", "containingPart")
    assert result.success, result.reason
    assert len(seen) >= 2 and not np.allclose(seen[0], seen[-1])   # another pose was taken
    assert p.arm.fingers_touching(p.world.part_geoms("can", "containingPart")) >= 2


def test_ik_keeps_the_forearm_off_the_upper_arm_where_the_elbow_folds():
    # Above a push start close to the base the elbow folds to its stop; a solution there
    # pressed the forearm's ring into the upper arm and the servo never settled.
    p = prims(("cup",), 5000)
    m = p.model
    body = {g: m.body(m.geom_bodyid[g]).name for g in p.arm.robot_geoms}
    upper = {g for g, b in body.items() if b.endswith(("b_base", "b_1", "b_2"))}
    fore = {g for g, b in body.items() if not b.endswith(("b_base", "b_1", "b_2", "b_3"))}
    folded = []

    def watch():
        for c in p.data.contact[: p.data.ncon]:
            if {c.geom1, c.geom2} & upper and {c.geom1, c.geom2} & fore:
                folded.append((m.geom(c.geom1).name, m.geom(c.geom2).name))
    p.arm.step_hooks.append(watch)
    result = PU.push(p, "cup", "containingPart")
    assert result.success, result.reason
    assert not folded, sorted(set(folded))


def test_a_part_covered_from_above_is_grasped_from_the_side():
    p = prims(("bottle",), 0)
    result = G.grasp(p, "bottle", "containingPart")
    assert result.success, result.reason
    approach = -p.arm.tcp_pose()[1][:, 2]               # the hand's approach axis
    assert approach[2] > -0.8                           # not straight down onto the neck
    assert p.arm.fingers_touching(p.world.part_geoms("bottle", "holdingPart")) == 0


def test_a_wrong_part_is_never_grasped_instead(monkeypatch):
    """Tell the grasp the handle is where the blade is (a geometry error): it must notice
    that the fingers are not on the handle, let go, and say what they touched."""
    p = prims(("knife",), 0)
    blade = p.geometry("knife", "cuttingPart")
    true_geometry = p.geometry
    monkeypatch.setattr(p, "geometry", lambda obj, part: blade if part == "holdingPart"
                        else true_geometry(obj, part))
    z0 = body_z(p, "knife")
    result = G.grasp(p, "knife", "holdingPart")
    assert not result.success
    assert "holdingPart" in result.reason and "cuttingPart(knife)" in result.reason
    assert p.held is None
    assert abs(body_z(p, "knife") - z0) < 0.01                 # it was not lifted
    assert p.arm.fingers_touching(p.world.part_geoms("knife")) == 0


def test_unreachable_grasp_is_reported_without_moving():
    p = prims(("cup",), 0, placements={"cup": (0.80, 0.44, 0.0)})   # far corner of the table
    q0 = p.arm.q.copy()
    result = G.grasp(p, "cup", "containingPart")
    assert not result.success and "unreachable" in result.reason
    assert p.arm.sim_time == 0.0 and np.array_equal(p.arm.q, q0)


@pytest.mark.parametrize("obj,part,seed", [("remote", "holdingPart", 0),
                                           ("mug", "containingPart", 1),
                                           ("chair", "supportingPart", 0)])
def test_push_moves_the_object_along_without_tipping_it(obj, part, seed):
    p = prims((obj,), seed)
    body = p.world.object_body(obj)
    com0 = p.data.subtree_com[body].copy()
    rot0 = p.world.object_pose(obj)[1]
    result = PU.push(p, obj, part)
    assert result.success, result.reason
    moved = p.data.subtree_com[body] - com0
    assert np.linalg.norm(moved[:2]) >= 0.06                   # 8 cm commanded
    assert abs(moved[2]) < 0.01
    assert tilt_deg(rot0, p.world.object_pose(obj)[1]) < 10
    assert not contacts.touching(p.data, p.world.body_geoms(obj), p.arm.robot_geoms)


@pytest.mark.parametrize("placements", [
    # e2e trial 7603: the lane crosses the hammer's handle at about 45°, its nearest end
    # 6 cm to the side of the lane; the fist goes on until it meets the handle on the
    # lane's line, not only 3 cm past that end.
    {"hammer": (0.521, 0.013, 0.379), "cup": (0.314, -0.055, -2.358),
     "knife": (0.531, 0.317, -0.385)},
    # e2e trial 7301: from the IK solution of the push start the push line was feasible,
    # from where the line down to it left the arm it was not; the lanes are planned as
    # they are moved, so the push takes one the arm can draw.
    {"knife": (0.572, 0.111, 2.552), "switch": (0.360, -0.068, 2.954),
     "bowl": (0.458, -0.233, 1.974)},
], ids=["a long handle crossed at a slant", "planned from where its line down ends"])
def test_a_push_of_a_thin_tool_pinned_as_on_an_e2e_trial_moves_it(placements):
    obj = next(iter(placements))                  # the pushed tool; the rest stand by
    p = prims(tuple(placements), 0, placements=placements)
    body = p.world.object_body(obj)
    com0 = p.data.subtree_com[body].copy()
    result = PU.push(p, obj, "holdingPart")
    assert result.success, result.reason
    assert np.linalg.norm((p.data.subtree_com[body] - com0)[:2]) >= 0.06


def test_a_grasp_does_not_sweep_the_hand_through_another_object_on_the_way():
    # The table of e2e trial 7603 (its placements, the can's drops, the IK's restarts
    # seeded as there): the straight joint path from home to the first grasp found for
    # the can swept the open hand through the bottle beside it.
    world, _ = L.build_world(("mug", "can", "bowl", "bottle"), liquid={"can": 12}, seed=7603)
    p = P.Primitives(C.Arm(world, seed=7603))
    others = {o: p.world.object_pose(o)[0].copy() for o in ("mug", "bowl", "bottle")}
    result = G.grasp(p, "can", "containingPart")
    assert result.success, result.reason
    for obj, pos in others.items():
        assert np.linalg.norm(p.world.object_pose(obj)[0] - pos) < 0.005, obj


def test_push_goes_on_until_the_object_has_moved_the_distance(monkeypatch):
    """A push is judged on the object: if it lags the fist (here the fist's first push
    line is cut to 60 %), the fist goes on by what is missing."""
    p = prims(("remote",), 0)
    body = p.world.object_body("remote")
    com0 = p.data.subtree_com[body].copy()
    line, cut = p.arm.move_line, []

    def short_first_push(pos, rot=None, *args, what="target", **kwargs):
        if what == "push end" and not cut:
            here = p.arm.tcp_pose()[0]
            pos = here + 0.6 * (np.asarray(pos) - here)
            cut.append(pos)
        return line(pos, rot, *args, what=what, **kwargs)
    monkeypatch.setattr(p.arm, "move_line", short_first_push)
    result = PU.push(p, "remote", "holdingPart")
    assert cut and result.success, result.reason
    moved = float(np.linalg.norm((p.data.subtree_com[body] - com0)[:2]))
    assert PU.PUSH_FRACTION * PU.PUSH_DISTANCE <= moved < PU.PUSH_DISTANCE + PU.PUSH_MORE


@pytest.mark.parametrize("obj,seed", [("remote", 0), ("switch", 1)])
def test_press_travels_the_button_and_it_springs_back(obj, seed):
    p = prims((obj,), seed)
    button = min(p.world.part_geoms(obj, "buttonPart"), key=lambda g: p.model.geom(g).name)
    joint = next(j for j in range(p.model.njnt)
                 if p.model.jnt_bodyid[j] == p.model.geom_bodyid[button]
                 and p.model.jnt_type[j] == mujoco.mjtJoint.mjJNT_SLIDE)
    adr, travel = p.model.jnt_qposadr[joint], abs(p.model.jnt_range[joint][0])
    deepest = []
    p.arm.step_hooks.append(lambda: deepest.append(-p.data.qpos[adr]))
    result = PR.press(p, obj, "buttonPart")
    assert result.success, result.reason
    assert max(deepest) >= 0.75 * travel
    assert -p.data.qpos[adr] < 0.25 * travel                  # back up after release


def test_place_needs_something_in_the_hand_then_rests_it_on_the_target():
    p = prims(("knife", "table"), 3)
    empty = PL.place_on(p, ("table", "supportingPart"))
    assert not empty.success and "nothing in the hand" in empty.reason
    assert G.grasp(p, "knife", "holdingPart").success
    result = PL.place_on(p, ("table", "supportingPart"))
    assert result.success, result.reason
    assert p.held is None
    knife = p.world.part_geoms("knife")
    assert contacts.touching(p.data, knife, p.world.part_geoms("table", "supportingPart"))
    assert not contacts.touching(p.data, knife, p.arm.robot_geoms)
    pos = p.world.object_pose("knife")[0]
    p.arm.wait(0.5)
    assert np.linalg.norm(p.world.object_pose("knife")[0] - pos) < 0.002    # at rest


def test_place_on_the_chair_seat():
    p = prims(("toothbrush", "chair"), 0)
    assert G.grasp(p, "toothbrush", "holdingPart").success
    result = PL.place_on(p, ("chair", "supportingPart"))
    assert result.success, result.reason
    assert body_z(p, "toothbrush") < W.TABLE_TOP_Z - 0.1       # down on the seat, not the table
    assert contacts.touching(p.data, p.world.part_geoms("toothbrush"),
                             p.world.part_geoms("chair", "supportingPart"))


def test_hand_over_turns_the_knife_handle_to_the_user():
    p = prims(("knife",), 1)
    assert G.grasp(p, "knife", "cuttingPart").success
    result = H.hand_over(p)
    assert result.success, result.reason
    tcp = p.arm.tcp_pose()[0]
    assert np.linalg.norm(tcp - H.HANDOVER_POS) < 0.03
    handle = p.world.part_geoms("knife", "holdingPart")
    towards = np.mean([p.data.geom_xpos[g] for g in handle], axis=0)[:2] - tcp[:2]
    user = H.USER_POS - tcp[:2]
    assert towards @ user / (np.linalg.norm(towards) * np.linalg.norm(user)) > 0.7
    assert p.arm.fingers_touching(p.world.part_geoms("knife", "cuttingPart")) >= 2


def test_a_bottle_held_by_its_body_is_handed_over_upright():
    """The neck stands over the grip: no side of it to turn towards the user, so the
    hand-over does not ask for one."""
    p = prims(("bottle",), 3)
    assert G.grasp(p, "bottle", "containingPart").success
    result = H.hand_over(p)
    assert result.success, result.reason
    assert result.details["facing"] is None
    up = p.world.object_pose("bottle")[1][:, 2]
    assert up[2] > math.cos(math.radians(15))                # still upright
