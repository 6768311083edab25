"""Tool use: liquid drops, the six tool-use actions judged on the simulation state the test
reads itself, the SPEC §4 multi-object rows through the executor. Seeded trials, small N."""
import math

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

from robot import contacts  # noqa: E402
from robot import parts as P  # noqa: E402
from robot.errors import RobotError  # noqa: E402
from robot import evaluate  # noqa: E402
from robot import executor as E  # noqa: E402
from robot import grasp as G  # noqa: E402
from robot import liquid as L  # noqa: E402
from robot import placement as PL  # noqa: E402
from robot import pour as PO  # noqa: E402
from robot import strokes as ST  # noqa: E402
from robot import tool_use as T  # noqa: E402
from robot import world as W  # noqa: E402
from robot.control import Arm  # noqa: E402
from robot.planning import Plan, rotation  # noqa: E402
from robot.primitives import Primitives  # noqa: E402


def run(use, action, obj, part, target):
    """One tool-use step through the executor's table of actions."""
    return E.TOOL_ACTIONS[action](use, obj, part, None if target == ("default", None)
                                  else target)


def tools(objects, seed, liquid=None, placements=None):
    if liquid:
        world, liquids = L.build_world(objects, liquid=liquid, seed=seed, placements=placements)
    else:
        world, liquids = W.build_world(objects, seed=seed, placements=placements), {}
    arm = Arm(world, seed=seed)
    prims = Primitives(arm)
    return world, arm, prims, T.ToolUse(prims, liquids), liquids


def held(objects, tool, seed, liquid=None):
    world, arm, prims, use, liquids = tools(objects, seed, liquid)
    grasp = G.grasp(prims, tool, "holdingPart")
    assert grasp.success, grasp.reason
    return world, arm, prims, use, liquids


# --- liquid ------------------------------------------------------------------------------

def test_cavities_read_from_the_container_files():
    catalogue = W.available_objects()
    bottle = L.cavity_of(catalogue["bottle"])
    assert bottle.solid                       # stacked cylinders: a liner holds the drops
    assert bottle.radius == pytest.approx(0.024 - L.LINER_WALL)    # the neck, less a wall
    assert bottle.rim == pytest.approx(0.14)   # open at the top of the neck
    mug = L.cavity_of(catalogue["mug"])
    assert not mug.solid
    assert mug.floor == pytest.approx(0.006) and mug.rim == pytest.approx(0.09)
    assert 0.030 < mug.radius < 0.037          # the inner faces of the wall segments
    with pytest.raises(RobotError, match="knife.*no containingPart"):
        L.cavity_of(catalogue["knife"])


def test_lattice_fills_from_the_floor_and_refuses_overfilling():
    cavity = L.Cavity(radius=0.011, floor=0.003, rim=0.19, solid=True)
    pts = L.lattice(cavity, 12)
    assert len(pts) == 12 and np.all(np.diff(pts[:, 2]) > 0)    # one column up the neck
    assert pts[0, 2] == pytest.approx(0.003 + L.RADIUS + L.SPACING)
    with pytest.raises(RobotError, match="only 17 drops"):
        L.lattice(cavity, 40)


def test_drops_rest_inside_their_container_and_are_unlabelled():
    world, liquids = L.build_world(("bottle", "mug"), liquid={"bottle": 12, "mug": 10}, seed=1,
                                   arm=False)
    for _ in range(500):                       # 1 s: they settle, nothing leaks
        mujoco.mj_step(world.model, world.data)
    assert liquids["bottle"].inside(world, "bottle") == 12
    assert liquids["mug"].inside(world, "mug") == 10
    assert liquids["bottle"].inside(world, "mug") == 0
    assert all(world.geom_label(g) is None for g in liquids["mug"].geoms)
    plain = W.build_world(("bottle", "mug"), seed=1, arm=False)
    for obj in ("bottle", "mug"):     # the same labelled geoms as the world without liquid
        assert ({world.model.geom(g).name for g in world.part_geoms(obj)}
                == {plain.model.geom(g).name for g in plain.part_geoms(obj)})


def test_liquid_for_an_object_not_in_the_world_is_refused():
    with pytest.raises(RobotError, match="liquid for 'cup': not one of the world's objects"):
        L.build_world(("mug",), liquid={"cup": 5})


# --- the six actions ---------------------------------------------------------------------

def contact_travel(arm, tool, surface, gap: float = 0.04):
    """A step hook recording each stroke of ``tool`` on ``surface`` (geom ids): how far the
    tool geoms' middle travels while they touch (breaks shorter than ``gap`` seconds
    bridged: a sliding edge chatters) — the test's own reading of the strokes."""
    strokes, state = [], {"start": None, "last": None, "off": 0}
    steps = int(round(gap / arm.model.opt.timestep))

    def hook():
        here = arm.data.geom_xpos[list(tool)].mean(axis=0).copy()
        if contacts.touching(arm.data, tool, surface):
            state["start"] = here if state["start"] is None else state["start"]
            state["last"], state["off"] = here, 0
        elif state["start"] is not None:
            state["off"] += 1
            if state["off"] > steps:
                strokes.append(float(np.linalg.norm((state["last"] - state["start"])[:2])))
                state["start"] = None
    arm.step_hooks.append(hook)

    def done():
        if state["start"] is not None:
            strokes.append(float(np.linalg.norm((state["last"] - state["start"])[:2])))
            state["start"] = None
        return strokes
    return done


def test_pour_from_the_bottle_lands_most_drops_in_the_mug():
    # A friction grip slips at deep tilts now and then (robot-eval: pourWith bottle -> mug
    # 15/16), so three scenes are poured and two must land; each success is judged on the
    # state the test reads itself, each failure must say which check failed.
    landed = 0
    for seed in (1, 2, 3):
        world, arm, prims, use, liquids = held(("bottle", "mug"), "bottle", seed=seed,
                                               liquid={"bottle": 12})
        tilts, noslip = [], set()
        body = world.object_body("bottle")
        arm.step_hooks.append(lambda: tilts.append(math.degrees(math.acos(
            np.clip(world.data.xmat[body].reshape(3, 3)[2, 2], -1, 1)))))
        arm.step_hooks.append(lambda: noslip.add(int(world.model.opt.noslip_iterations)))
        result = PO.pour_with(use, "bottle", "containingPart", ("mug", "containingPart"))
        assert noslip == {W.FIRM_GRIP_NOSLIP_ITERATIONS}           # the whole pour in a firm grip
        assert world.model.opt.noslip_iterations == 0              # and only the pour
        if not result.success:
            assert any(why in result.reason for why in ("slipped out", "not over", "drops in"))
            continue
        landed += 1
        assert max(tilts) >= 95                                   # past horizontal
        assert liquids["bottle"].inside(world, "mug") >= 8        # most of the 12 drops
        assert world.object_pose("mug")[1][2, 2] > math.cos(math.radians(5))   # mug upright
        assert prims.held == ("bottle", "holdingPart")
    assert landed >= 2


def in_hand(arm, world, obj) -> np.ndarray:
    """The object's orientation in the hand's frame (the test's own reading)."""
    return arm.tcp_pose()[1].T @ world.data.xmat[world.object_body(obj)].reshape(3, 3)


def test_a_firm_grip_holds_a_tipped_bowl_still_in_the_hand():
    # The hand as if tipped 100° about its x axis (gravity turned instead, so that the
    # grip alone is tried, not the arm's reach): the soft contacts let the bowl creep
    # round in the fingers by degrees within 3 s; the noslip post-solver holds it.
    turned = {}
    for firm in (False, True):
        world, arm, prims, _, _ = tools(("bowl",), seed=1)
        assert G.grasp(prims, "bowl", "containingPart").success
        before = in_hand(arm, world, "bowl")
        x = arm.tcp_pose()[1][:, 0]
        world.model.opt.gravity[:] = rotation(x, math.radians(100)) @ world.model.opt.gravity
        if firm:
            with world.firm_grip():
                arm.wait(3.0)
        else:
            arm.wait(3.0)
        after = in_hand(arm, world, "bowl")
        turned[firm] = math.degrees(math.acos(np.clip((np.trace(before.T @ after) - 1) / 2,
                                                      -1, 1)))
        assert prims.held == ("bowl", "containingPart")
    assert turned[True] < 0.5 < 2.0 < turned[False], turned


def test_pour_needs_the_container_in_the_hand_and_a_receiver():
    _, _, prims, use, _ = tools(("bottle", "mug"), seed=1, liquid={"bottle": 4})
    result = run(use, "pourWith", "bottle", "containingPart", ("mug", "containingPart"))
    assert not result.success and "bottle is not in the hand" in result.reason
    assert prims.arm.sim_time == 0.0
    assert G.grasp(prims, "bottle", "holdingPart").success
    result = run(use, "pourWith", "bottle", "containingPart", None)
    assert not result.success and "nothing to pour into" in result.reason
    result = run(use, "insertInTo", "bottle", None, None)
    assert not result.success and "nothing to insert into" in result.reason
    result = run(use, "pourWith", "mug", "containingPart", ("bottle", "containingPart"))
    assert not result.success and "the hand holds bottle, not mug" in result.reason


def test_cut_strokes_the_blade_along_the_table():
    world, arm, _, use, _ = held(("knife", "table"), "knife", seed=0)
    strokes = contact_travel(arm, world.part_geoms("knife", "cuttingPart"),
                             world.part_geoms("table", "supportingPart"))
    result = run(use, "cutWith", "knife", "cuttingPart", ("table", "supportingPart"))
    assert result.success, result.reason
    assert max(strokes()) >= 0.05                # the blade slid 5 cm along the table top


def test_a_cut_whose_forward_stroke_the_ik_cannot_find_retraces_the_back_stroke():
    # Pinned as on e2e trial 7302: from the end of the back stroke the IK found no line
    # forward with the blade pressed on the table; the stroke back is that line's joints.
    world, arm, prims, use, _ = tools(("knife", "chair", "scoop"), 0, placements={
        "knife": (0.436, 0.162, 0.203), "chair": (0.045, 0.572, -1.571),
        "scoop": (0.274, -0.218, -0.378)})
    assert G.grasp(prims, "knife", "holdingPart").success
    result = run(use, "cutWith", "knife", "cuttingPart", None)
    assert result.success, result.reason
    assert "unreachable" not in result.reason
    assert len(result.details["strokes_m"]) == 2          # both strokes drawn


def test_a_short_cut_fails_its_check_with_the_stroke_length(monkeypatch):
    monkeypatch.setattr(ST, "CUT_LENGTH", 0.025)
    world, arm, _, use, _ = held(("knife",), "knife", seed=0)
    strokes = contact_travel(arm, world.part_geoms("knife", "cuttingPart"), [world.table_geom])
    result = run(use, "cutWith", "knife", "cuttingPart", None)
    assert not result.success
    assert "longest stroke in contact" in result.reason and "need 5 cm" in result.reason
    assert strokes() and max(strokes()) < 0.05


def test_pound_hits_the_table_with_the_head_fast_enough():
    world, arm, _, use, _ = held(("hammer",), "hammer", seed=0)
    head = list(world.part_geoms("hammer", "poundingPart"))
    hits, state = [], {"prev": None, "touching": False}

    def hook():        # the head's downward speed in the step before each touch of the table
        z = float(world.data.geom_xpos[head, 2].mean())
        now = contacts.touching(world.data, head, [world.table_geom])
        if now and not state["touching"] and state["prev"] is not None:
            hits.append((state["prev"] - z) / world.model.opt.timestep)
        state["prev"], state["touching"] = z, now
    arm.step_hooks.append(hook)
    result = run(use, "poundWith", "hammer", "poundingPart", ("default", None))
    assert result.success, result.reason
    fast = [v for v in hits if v >= 0.15]
    assert len(fast) >= ST.BLOWS                          # blows, not a set-down


def test_a_blow_is_aimed_through_the_surface_as_deep_as_the_arm_can_draw(monkeypatch):
    """The spot is chosen for a line 5 cm through the table (the blow ends its slowing down
    below the surface); where no spot allows it, the blow is aimed 2 cm through. Each blow
    aims at the depth its spot was chosen for."""
    from robot.planning import Plan

    world, arm, _, use, _ = held(("hammer",), "hammer", seed=0)
    tried, lines = [], []
    plan_poses = ST.plan_poses

    def deep_unreachable(arm_, poses, *args, **kwargs):
        # the way down from the raised pose to the surface pose: raise + depth below
        depth = round(float(poses[1][1][2] - poses[2][1][2])
                      - (ST.POUND_RAISE - ST.APPROACH_ABOVE), 4)
        if depth not in tried:
            tried.append(depth)
        if depth > 0.03:
            return Plan((), "the surface unreachable in a straight line from above "
                            "the spot")
        return plan_poses(arm_, poses, *args, **kwargs)
    monkeypatch.setattr(ST, "plan_poses", deep_unreachable)
    move_line = arm.move_line

    def recording(pos, *args, **kwargs):
        if kwargs.get("what") in ("raise", "blow"):
            lines.append(np.array(pos))
        return move_line(pos, *args, **kwargs)
    monkeypatch.setattr(arm, "move_line", recording)
    result = run(use, "poundWith", "hammer", "poundingPart", None)
    assert tried == list(ST.POUND_THROUGH) and len(lines) == 2 * ST.BLOWS
    for raised, blow in zip(lines[::2], lines[1::2]):        # contact + 10 cm, contact - 2 cm
        assert raised[2] - blow[2] == pytest.approx(ST.POUND_RAISE + ST.POUND_THROUGH[-1])
    assert "impact speeds" in result.reason


def test_a_spot_where_the_blow_would_land_slowly_is_passed_over(monkeypatch):
    """A free spot near the arm's base put first: there the joints' limits cap the blow's
    TCP speed under the impact speed (blows landed at 0.11 m/s). The spot is judged
    on the timed plan before the arm goes, and the hammer strikes at another one, fast."""
    world, arm, _, use, _ = held(("hammer",), "hammer", seed=0)
    near_base = np.array([0.25, 0.10, world.table_top_z])
    spots = ST.free_spots
    monkeypatch.setattr(ST, "free_spots", lambda *a: [near_base] + list(spots(*a)))
    head = list(world.part_geoms("hammer", "poundingPart"))
    landed = []
    arm.step_hooks.append(lambda: landed.append(world.data.geom_xpos[head, :2].mean(axis=0))
                          if contacts.touching(world.data, head, [world.table_geom]) else None)
    result = run(use, "poundWith", "hammer", "poundingPart", None)
    assert result.success, result.reason
    assert min(result.details["impact_speeds"]) >= ST.IMPACT_SPEED
    assert landed and min(np.linalg.norm(x - near_base[:2]) for x in landed) > 0.05


def test_a_slow_blow_is_no_pound(monkeypatch):
    monkeypatch.setattr(ST, "POUND_SPEED", 0.01)
    _, _, _, use, _ = held(("hammer",), "hammer", seed=0)
    result = run(use, "poundWith", "hammer", "poundingPart", None)
    assert not result.success and "impact speeds" in result.reason


def test_a_spot_where_the_tool_meets_something_else_first_hands_over_to_the_next(monkeypatch):
    """The first way down is stopped by a touch that is not the brush on the table (as a
    finger meeting a neighbour would stop it): the arm backs up and brushes the table at the
    next free spot."""
    from robot.control import Motion

    world, arm, _, use, _ = held(("toothbrush",), "toothbrush", seed=0)
    move_line, downs = arm.move_line, []

    def first_down_stopped(pos, *args, **kwargs):
        if kwargs.get("what") == "down to the surface":
            downs.append(np.array(pos))
            if len(downs) == 1:
                return Motion(True, "stopped on contact", stopped_by_guard=True)
        return move_line(pos, *args, **kwargs)
    monkeypatch.setattr(arm, "move_line", first_down_stopped)
    result = run(use, "brushWith", "toothbrush", "brushingPart", None)
    assert result.success, result.reason
    # the next spot is not one of the grid's neighbours of the first (the same neighbour
    # would stop it again): the TCP moves with the spot, by at least SPOT_AWAY
    assert len(downs) >= 2 and np.linalg.norm(downs[1][:2] - downs[0][:2]) >= ST.SPOT_AWAY


def test_a_spot_whose_line_above_fails_from_where_the_loaded_arm_stands_hands_over(
        monkeypatch):
    """The short line to above the first spot, planned from the plan's solution, made
    unplannable from where the arm stands (the first line planned from the arm's own
    joints): the brush is brought down at the next spot instead of failing."""
    world, arm, _, use, _ = held(("toothbrush",), "toothbrush", seed=0)
    plan_line, move_line, refused, downs = arm.plan_line, arm.move_line, [], []

    def first_from_here_refused(pos, rot=None, start_q=None):
        if start_q is None and not refused:
            refused.append(np.array(pos))
            return None
        return plan_line(pos, rot, start_q)

    def recording(pos, *args, **kwargs):
        if kwargs.get("what") == "down to the surface":
            downs.append(np.array(pos))
        return move_line(pos, *args, **kwargs)
    monkeypatch.setattr(arm, "plan_line", first_from_here_refused)
    monkeypatch.setattr(arm, "move_line", recording)
    result = run(use, "brushWith", "toothbrush", "brushingPart", None)
    assert result.success, result.reason
    assert len(refused) == 1 and downs                            # all at another spot
    assert min(np.linalg.norm(d[:2] - refused[0][:2]) for d in downs) > 0.005


def test_a_blow_with_no_straight_line_down_from_the_raised_hammer_goes_back_the_way_up(
        monkeypatch):
    """The straight line of each blow, from 10 cm above the spot to below the surface, made
    unplannable (as the IK's branch jump near the base makes it at some spots): the blow
    follows the way up backwards and still strikes fast enough."""
    world, arm, _, use, _ = held(("hammer",), "hammer", seed=0)
    plan_line, refused = arm.plan_line, []

    def no_blow_line(pos, rot=None, start_q=None):
        # the blow is the only line from where the arm stands longer than the raise
        if start_q is None and arm.tcp_pose()[0][2] - pos[2] > ST.POUND_RAISE + 0.03:
            refused.append(pos)
            return None
        return plan_line(pos, rot, start_q)
    monkeypatch.setattr(arm, "plan_line", no_blow_line)
    result = run(use, "poundWith", "hammer", "poundingPart", None)
    assert len(refused) >= ST.BLOWS
    assert result.success, result.reason
    assert min(result.details["impact_speeds"]) >= ST.IMPACT_SPEED


def test_brush_makes_two_strokes_in_contact(monkeypatch):
    """Two strokes in contact, both drawn the same way (towards the handle: a pushed brush
    lifts off), the brush carried back between them."""
    world, arm, _, use, _ = held(("toothbrush",), "toothbrush", seed=0)
    strokes = contact_travel(arm, world.part_geoms("toothbrush", "brushingPart"),
                             [world.table_geom])
    move_line, drawn = arm.move_line, []

    def recording(pos, *args, **kwargs):
        start = arm.tcp_pose()[0]
        motion = move_line(pos, *args, **kwargs)
        if kwargs.get("what") == "stroke":
            drawn.append((arm.tcp_pose()[0] - start)[:2])
        return motion
    monkeypatch.setattr(arm, "move_line", recording)
    result = run(use, "brushWith", "toothbrush", "brushingPart", None)
    assert result.success, result.reason
    assert sum(1 for x in strokes() if x >= 0.03) >= 2
    assert len(drawn) == ST.BRUSH_STROKES and float(drawn[0] @ drawn[1]) > 0


def test_a_brush_stroke_that_rode_off_the_surface_is_drawn_again_pressed_deeper(monkeypatch):
    """The table of e2e trial 7501 (its placements, the IK's restarts seeded as there):
    pressed 4 mm below the touch, the brush stayed in contact for 8 mm of its first 6 cm
    stroke (the arm stood 3 mm above its line under the table's push). A stroke short of
    3 cm is drawn again from its start, pressed deeper, until both strokes are made."""
    world, arm, prims, use, _ = tools(("toothbrush", "table", "can", "scoop"), 7501)
    assert G.grasp(prims, "toothbrush", "holdingPart").success
    lowered = []
    below = arm.move_line

    def recording(pos, *args, **kwargs):
        if kwargs.get("what") == "stroke":
            lowered.append(float(arm.tcp_pose()[0][2] - pos[2]))
        return below(pos, *args, **kwargs)
    monkeypatch.setattr(arm, "move_line", recording)
    result = run(use, "brushWith", "toothbrush", "brushingPart", ("table", "supportingPart"))
    assert result.success, result.reason
    lengths = result.details["strokes_m"]
    assert len(lengths) > ST.BRUSH_STROKES                       # a stroke was drawn again
    assert lengths[0] < ST.BRUSH_LENGTH and sum(x >= ST.BRUSH_LENGTH for x in lengths) >= 2
    assert max(lowered) > min(lowered) + 0.002                   # and pressed deeper


def test_scoop_slides_on_the_table():
    world, arm, _, use, _ = held(("scoop",), "scoop", seed=0)
    strokes = contact_travel(arm, world.part_geoms("scoop", "scoopingPart"), [world.table_geom])
    result = run(use, "scoopWith", "scoop", "scoopingPart", None)
    assert result.success, result.reason
    assert max(strokes()) >= 0.03


def test_scoop_into_the_bowl_carries_drops_out():
    world, _, _, use, liquids = held(("scoop", "bowl"), "scoop", seed=2, liquid={"bowl": 12})
    result = run(use, "scoopWith", "scoop", "scoopingPart", ("bowl", "containingPart"))
    assert result.success, result.reason
    # Drops out of the bowl and up with the scoop, above the bowl's rim.
    rim = world.object_pose("bowl")[0][2] + L.container_cavity(world, "bowl").rim
    lifted = liquids["bowl"].positions(world.data)[:, 2] > rim + 0.01
    assert lifted.sum() >= 1
    assert liquids["bowl"].inside(world, "bowl") <= 12 - lifted.sum()


def test_the_scoop_comes_above_the_bowl_without_pushing_it():
    # Pinned as in an e2e trial where the straight joint move above the bowl swept the
    # dipping scoop through it and pushed it 4 cm: the way round by home is taken.
    world, arm, prims, use, _ = tools(("scoop", "bowl"), 0, liquid={"bowl": 12},
                                      placements={"scoop": (0.5393, 0.2907, -0.0153),
                                                  "bowl": (0.3783, 0.112, 2.0317)})
    assert G.grasp(prims, "scoop", "holdingPart").success
    bowl0 = world.object_pose("bowl")[0]
    moved = []
    arm.step_hooks.append(lambda: moved.append(
        np.linalg.norm(world.object_pose("bowl")[0][:2] - bowl0[:2])))
    result = run(use, "scoopWith", "scoop", "scoopingPart", ("bowl", "containingPart"))
    assert result.success, result.reason
    assert max(moved) < 0.01


def no_line_down(arm, monkeypatch, failing):
    """Make the scoop's straight line down into the container (its only line planned from
    where the arm stands, by ``move_line``) unplannable on the calls numbered in ``failing``;
    return the TCP rotations the arm came above the container at (its joint moves with the
    scoop held)."""
    plan_line, move, calls, aboves = arm.plan_line, arm.move_joints_clear, [], []

    def line(pos, rot=None, start_q=None):
        if start_q is None:
            calls.append(pos)
            if len(calls) in failing:
                return None
        return plan_line(pos, rot, start_q)

    def recorded(q, *args, **kwargs):
        motion = move(q, *args, **kwargs)
        aboves.append(arm.tcp_pose()[1])
        return motion
    monkeypatch.setattr(arm, "plan_line", line)
    monkeypatch.setattr(arm, "move_joints_clear", recorded)
    return aboves


def test_a_scoop_with_no_straight_line_down_comes_above_the_bowl_on_the_next_heading(
        monkeypatch):
    # Seed 2's pass (the test above) with its first line down unreachable: nothing has
    # entered the bowl, so the next heading (turned 45° about the vertical) is taken.
    world, arm, _, use, _ = held(("scoop", "bowl"), "scoop", seed=2, liquid={"bowl": 12})
    aboves = no_line_down(arm, monkeypatch, failing={1})
    result = run(use, "scoopWith", "scoop", "scoopingPart", ("bowl", "containingPart"))
    turned = math.degrees(math.acos(np.clip((np.trace(aboves[1] @ aboves[0].T) - 1) / 2, -1, 1)))
    assert len(aboves) == 2 and turned == pytest.approx(45, abs=1)
    assert result.details["passed_m"] >= 0.03, result.reason
    assert "straight line" not in result.reason


def test_a_scoop_with_no_straight_line_down_on_any_heading_says_so(monkeypatch):
    world, arm, _, use, _ = held(("scoop", "bowl"), "scoop", seed=2, liquid={"bowl": 12})
    aboves = no_line_down(arm, monkeypatch, failing=range(1, 99))
    result = run(use, "scoopWith", "scoop", "scoopingPart", ("bowl", "containingPart"))
    assert not result.success and len(aboves) >= 2
    assert result.details["passed_m"] == 0.0
    assert "into the container unreachable in a straight line" in result.reason


def test_the_scoop_turns_up_on_the_floor_and_keeps_what_it_gathered():
    # The table of e2e trial 8000 (placements, the bowl's drops, the IK's restarts seeded
    # as there): the scoop gathered 4 or 5 drops at each of its 3 passes and lost them all
    # while it turned up with its corner rising off the floor.
    world, arm, prims, use, liquids = tools(
        ("scoop", "bowl", "mug", "knife"), 8000, liquid={"bowl": 12},
        placements={"scoop": (0.3309, -0.0688, 0.4054), "bowl": (0.5045, 0.2163, -2.7039),
                    "mug": (0.5493, -0.2403, 0.3776), "knife": (0.2545, 0.2933, 1.8684)})
    assert G.grasp(prims, "scoop", "holdingPart").success
    result = run(use, "scoopWith", "scoop", "scoopingPart", ("bowl", "containingPart"))
    assert result.success, result.reason
    rim = world.object_pose("bowl")[0][2] + L.container_cavity(world, "bowl").rim
    assert (liquids["bowl"].positions(world.data)[:, 2] > rim + 0.01).sum() >= 1


def test_the_dipped_scoop_is_level_across_its_front_edge():
    # Held off the handle's middle, the grip's direction to the scoop is a few degrees off
    # the tool's long axis; turned by that direction, the 90° dip made the yaw a 3-5° roll
    # that lifted one corner of the front edge off the floor (drops slipped under it).
    world, arm, _, use, _ = held(("scoop", "bowl"), "scoop", seed=2, liquid={"bowl": 12})
    rolls, sweep = [], arm.sweep

    def spy(*args, **kwargs):               # the turn up starts where the draw ended
        across = world.object_pose("scoop")[1][:, 1]
        rolls.append(math.degrees(math.asin(abs(float(across[2])))))
        return sweep(*args, **kwargs)
    arm.sweep = spy
    run(use, "scoopWith", "scoop", "scoopingPart", ("bowl", "containingPart"))
    assert rolls and max(rolls) < 1.5, rolls


def test_an_empty_scoop_is_drawn_through_again():
    # Seed 35: the first pass comes out empty; the second, headed for where the drops lie
    # now, brings some out.
    world, _, _, use, liquids = held(("scoop", "bowl"), "scoop", seed=35, liquid={"bowl": 12})
    result = run(use, "scoopWith", "scoop", "scoopingPart", ("bowl", "containingPart"))
    assert result.success, result.reason
    assert result.details["passes"] == 2 and result.reason.endswith("(pass 2)")
    rim = world.object_pose("bowl")[0][2] + L.container_cavity(world, "bowl").rim
    assert (liquids["bowl"].positions(world.data)[:, 2] > rim + 0.01).sum() >= 1


def test_scoop_passes_stop_at_the_first_full_one_the_cap_or_a_lost_tool(monkeypatch):
    from robot import scoop as SC
    world, _, prims, use, _ = held(("scoop", "bowl"), "scoop", seed=0, liquid={"bowl": 12})
    passes, holding = [], prims.held

    def fake(empties, drop_at=None):
        def one_pass(tu, label, obj, part, target, frame):
            passes.append(frame)
            if len(passes) == drop_at:
                tu.prim.held = None
            empty = len(passes) <= empties
            return SC.Result("scoopWith", not empty, "pass", {"empty": empty})
        return one_pass
    bowl = ("bowl", "containingPart")
    for empties, drop_at, want in ((1, None, 2), (99, None, SC.SCOOP_PASSES), (99, 1, 1)):
        passes.clear()
        monkeypatch.setattr(SC, "_scoop_pass", fake(empties, drop_at))
        result = SC.scoop_with(use, "scoop", "scoopingPart", bowl)
        assert len(passes) == want
        assert result.success == (want > empties)
        assert result.details.get("passes", 1) == want
        prims.held = holding


def test_pour_from_the_mug_into_the_bottle_mouth():
    world, _, _, use, liquids = held(("bottle", "mug"), "mug", seed=1, liquid={"mug": 12})
    result = run(use, "pourWith", "mug", "containingPart", ("bottle", "containingPart"))
    assert result.success, result.reason
    assert liquids["mug"].inside(world, "bottle") >= 8


def test_a_pour_servo_that_cannot_reach_the_tilt_at_its_aim_reaches_it_higher(monkeypatch):
    # The mug's pour of the test above with every servo correction refused while the lip
    # would stand less than 2 cm above its aim (as where the arm, folded near its base,
    # meets itself): the corrections take the lip higher over the same mouth, so the tilt
    # still passes the pouring angle and the drops still land in the bottle.
    world, arm, _, use, liquids = held(("bottle", "mug"), "mug", seed=1, liquid={"mug": 12})
    servo, tcp_for, solve_ik = PO._servo_pour, PO.tcp_for, arm.solve_ik
    state = {"aim": None, "goal": None, "raised": 0}

    def servoed(tu, body, cavity, axis, aim, top, tries):
        state["aim"] = np.asarray(aim, float)
        return servo(tu, body, cavity, axis, aim, top, tries)

    def goal_recorded(arm_, point_now, point_goal, turn, tcp=None):
        state["goal"] = np.asarray(point_goal, float)
        return tcp_for(arm_, point_now, point_goal, turn, tcp)

    def refused_low(pos, rot=None, q_start=None, restarts=2):
        if state["aim"] is not None and state["goal"][2] < state["aim"][2] + 0.02:
            return None
        if state["aim"] is not None:
            state["raised"] += 1
        return solve_ik(pos, rot, q_start, restarts)
    monkeypatch.setattr(PO, "_servo_pour", servoed)
    monkeypatch.setattr(PO, "tcp_for", goal_recorded)
    monkeypatch.setattr(arm, "solve_ik", refused_low)
    result = run(use, "pourWith", "mug", "containingPart", ("bottle", "containingPart"))
    assert state["raised"] > 0                      # the servo did move, raised
    assert result.details["max_tilt_deg"] >= math.degrees(PO.POUR_ANGLE), result.reason
    assert result.success, result.reason
    assert liquids["mug"].inside(world, "bottle") >= PO.POUR_FRACTION * 12


def test_a_carry_that_arrives_on_another_branch_pours_at_a_tilt_that_branch_reaches(
        monkeypatch):
    # The pour's plan made before the carry ends on joints the carry does not arrive at
    # (another branch: here a plan whose first joints are turned 1 rad from where the
    # carry ends), and from where the carry arrives the deepest tilt does not plan: the
    # pour is planned again from there at the next tilt, and pours.
    world, arm, _, use, liquids = held(("bottle", "mug"), "mug", seed=1, liquid={"mug": 12})
    plan_chain, carry = PO.plan_chain, PO._carry_over
    state = {"carried": False, "tops": []}

    def carried(*args):
        state["carried"] = True
        return carry(*args)

    def chain(arm_, poses, what, jump=1.2):
        if not what.startswith("pourWith"):           # the carry's own upright path
            return plan_chain(arm_, poses, what, jump)
        top = round(float(poses[-1][0].split()[1]))   # "tilt 108 deg"
        if not state["carried"]:
            plan = plan_chain(arm_, poses, what, jump)
            if plan.ok:        # another branch at the start
                return Plan((plan.joints[0] + [0, 0, 0, 0, 0, 1.0],) + plan.joints[1:])
            return plan
        state["tops"].append(top)
        if top == round(math.degrees(PO.POUR_TILTS_OPEN[0])):
            return Plan((), f"{what}: refused")
        return plan_chain(arm_, poses, what, jump)
    monkeypatch.setattr(PO, "_carry_over", carried)
    monkeypatch.setattr(PO, "plan_chain", chain)
    result = run(use, "pourWith", "mug", "containingPart", ("bottle", "containingPart"))
    deepest, next_one = (round(math.degrees(t)) for t in PO.POUR_TILTS_OPEN)
    assert state["tops"][:2] == [deepest, next_one]
    assert result.success, result.reason
    assert result.details["max_tilt_deg"] < deepest - 2      # poured at the next tilt
    assert liquids["mug"].inside(world, "bottle") >= PO.POUR_FRACTION * 12


def test_a_pour_follows_a_target_nudged_on_the_way(monkeypatch):
    # The bottle of the mug's pour above slid 3 cm away from the hand while the mug was
    # carried to the pour's start (as a carried container brushing it does): the stream is
    # aimed at the bottle's mouth where it is then, not where the pour was planned.
    world, arm, _, use, liquids = held(("bottle", "mug"), "mug", seed=1, liquid={"mug": 12})
    carry = PO._carry_over
    body = world.object_body("bottle")
    qadr = world.model.jnt_qposadr[world.model.body_jntadr[body]]
    start = world.object_pose("bottle")[0].copy()

    def nudged(*args):
        motion = carry(*args)
        away = world.object_pose("bottle")[0][:2] - arm.tcp_pose()[0][:2]
        world.data.qpos[qadr:qadr + 2] += 0.03 * away / np.linalg.norm(away)
        world.data.qvel[:] = 0.0
        mujoco.mj_forward(world.model, world.data)
        return motion
    monkeypatch.setattr(PO, "_carry_over", nudged)
    result = run(use, "pourWith", "mug", "containingPart", ("bottle", "containingPart"))
    assert np.linalg.norm(world.object_pose("bottle")[0][:2] - start[:2]) > 0.025
    assert result.success, result.reason
    assert liquids["mug"].inside(world, "bottle") >= PO.POUR_FRACTION * 12


def test_a_carry_with_no_upright_line_moves_freely_only_where_that_is_clear(monkeypatch):
    # The mug's pour into the bottle (seed 0) with no upright line to its start (the
    # fallback: a free joint move) and the first straight joint path it checks refused
    # (as where it would sweep the mug or the hand through the bottle): the free move
    # starts 5 cm higher, on a path that is clear, and the pour still lands.
    world, arm, _, use, liquids = held(("bottle", "mug"), "mug", seed=0, liquid={"mug": 12})
    path_clear, move_joints = arm.joint_path_clear, arm.move_joints
    state = {"refused_z": None, "free_from_z": []}
    monkeypatch.setattr(PO, "_upright_path", lambda tu, pos, rot: None)

    def clear(q_from, q_to, ignore=(), step=0.05, carried=None):
        if carried is not None and state["refused_z"] is None:
            state["refused_z"] = float(arm.tcp_pose()[0][2])    # checked from here
            return False
        return path_clear(q_from, q_to, ignore, step, carried)

    def free(q_target, *args, **kwargs):
        state["free_from_z"].append(float(arm.tcp_pose()[0][2]))
        return move_joints(q_target, *args, **kwargs)
    monkeypatch.setattr(arm, "joint_path_clear", clear)
    monkeypatch.setattr(arm, "move_joints", free)
    result = run(use, "pourWith", "mug", "containingPart", ("bottle", "containingPart"))
    assert state["refused_z"] is not None and len(state["free_from_z"]) == 1
    assert state["free_from_z"][0] == pytest.approx(state["refused_z"] + PO.CARRY_HIGHER[1],
                                                    abs=0.01)
    assert result.success, result.reason
    assert liquids["mug"].inside(world, "bottle") >= PO.POUR_FRACTION * 12


def test_pour_into_a_cup_at_the_far_corner_starts_nearer_to_it():
    # Set back beside a cup at the far corner of the staging region, the bowl's pour would
    # start out of the arm's reach (every heading); it starts nearer, clear of the cup's
    # rim, and the drops land in the cup all the same.
    (_, x_far), (y_near, _) = PL.TABLE_REGION
    world, _, prims, use, liquids = tools(("bowl", "cup"), 0, liquid={"bowl": 12},
                                          placements={"cup": (x_far, y_near, 0.0),
                                                      "bowl": (0.38, 0.0, 0.0)})
    assert G.grasp(prims, "bowl", "containingPart").success
    result = run(use, "pourWith", "bowl", "containingPart", ("cup", "containingPart"))
    assert result.success, result.reason
    assert result.details["setback"] < PO.POUR_SETBACKS[0]
    assert liquids["bowl"].inside(world, "cup") >= PO.POUR_FRACTION * 12


def test_insert_puts_the_bottle_tip_into_the_mug():
    world, _, prims, use, _ = held(("bottle", "mug"), "bottle", seed=1)
    result = run(use, "insertInTo", "bottle", None, ("mug", "containingPart"))
    assert result.success, result.reason
    bottom = P.points_of(world.model, world.data, world.part_geoms("bottle"))[:, 2].min()
    pos, rot = world.object_pose("mug")
    cavity = L.container_cavity(world, "mug")
    assert bottom < pos[2] + cavity.rim - 0.01                # 1 cm below the mug's rim
    assert world.object_pose("mug")[1][2, 2] > math.cos(math.radians(5))
    assert prims.held == ("bottle", "holdingPart")


def test_insert_turns_a_knife_held_lying_tip_down_into_the_cup():
    world, _, prims, use, _ = held(("knife", "cup"), "knife", seed=0)
    length = np.ptp(P.points_of(world.model, world.data, world.part_geoms("knife")), axis=0)
    assert length[2] < 0.05 < length[:2].max()            # picked lying from the table
    result = run(use, "insertInTo", "knife", None, ("cup", "containingPart"))
    assert result.success, result.reason
    pts = P.points_of(world.model, world.data, world.part_geoms("knife"))
    cavity = L.container_cavity(world, "cup")
    assert pts[:, 2].min() < world.object_pose("cup")[0][2] + cavity.rim - 0.01
    assert np.ptp(pts, axis=0)[2] > 0.1                   # it stands in the cup, tip down
    assert prims.held == ("knife", "holdingPart")


def test_a_hammer_turned_tip_down_for_the_mug_stays_in_the_hand():
    # Pinned as on e2e trial 7109: held by its handle, the hammer is turned handle down,
    # its head above the grip, on the way above the mug; at the joints' full speed the
    # turn threw it out of the friction grip.
    world, arm, prims, use, _ = tools(("mug", "hammer", "bowl", "remote"), 7109,
                                      placements={"mug": (0.256, -0.019, 2.39),
                                                  "hammer": (0.431, 0.186, 0.85),
                                                  "bowl": (0.388, -0.255, 0.94),
                                                  "remote": (0.563, -0.305, 2.88)})
    assert G.grasp(prims, "hammer", "holdingPart").success
    result = run(use, "insertInTo", "hammer", None, ("mug", "containingPart"))
    assert result.success, result.reason
    assert prims.held == ("hammer", "holdingPart")
    assert arm.fingers_touching(world.part_geoms("hammer", "holdingPart")) >= 2


def test_a_carried_object_moves_with_the_hand_in_the_joint_path_check():
    # The can held: at the joints now the check's copy of it sits where it is; turned by
    # the base joint it stays put against the TCP. A bottle moved to where the can would
    # be there makes that joint path unclear with the can carried, and the contact found
    # there is the can's with the bottle.
    world, arm, prims, _, _ = tools(("can", "bottle"), seed=0)
    assert G.grasp(prims, "can", "containingPart").success
    body, bottle = world.object_body("can"), world.object_body("bottle")
    carried = arm.carried(body)
    q0 = arm.q
    arm._contacts_at(q0, carried)
    scratch = arm._scratch
    assert np.allclose(scratch.xpos[body], world.data.xpos[body], atol=1e-6)
    assert np.allclose(scratch.xmat[body], world.data.xmat[body], atol=1e-6)
    q1 = q0.copy()
    q1[0] += 0.6
    g, hit = arm._contacts_at(q1, carried)
    tcp, rot = scratch.site_xpos[arm.tcp].copy(), scratch.site_xmat[arm.tcp].reshape(3, 3)
    assert np.allclose(rot.T @ (scratch.xpos[body] - tcp), carried.offset, atol=1e-6)
    there = scratch.xpos[body].copy()
    assert arm.joint_path_clear(q0, q1, ignore=world.body_geoms("can"), carried=carried)
    qadr = world.model.jnt_qposadr[world.model.body_jntadr[bottle]]
    world.data.qpos[qadr:qadr + 3] = there + [0.0, 0.0, 0.02]
    mujoco.mj_forward(world.model, world.data)
    assert not arm.joint_path_clear(q0, q1, ignore=world.body_geoms("can"), carried=carried)
    g, hit = arm._contacts_at(q1, carried)
    assert carried.hits(g, hit, arm.is_robot)
    with pytest.raises(RobotError, match="no free joint"):
        arm.carried(world.table_body)


def test_insert_aims_again_at_a_target_nudged_on_the_way(monkeypatch):
    """The held tool's far end may push the target on the way above it (only the hand's
    own path is checked): the tip is aimed at the opening where it is then."""
    world, _, prims, use, _ = held(("knife", "cup"), "knife", seed=0)
    transit = use.arm.move_joints_clear
    body = world.object_body("cup")
    qadr = world.model.jnt_qposadr[world.model.body_jntadr[body]]
    start = world.object_pose("cup")[0].copy()

    def nudged(*args, **kwargs):
        motion = transit(*args, **kwargs)
        world.data.qpos[qadr:qadr + 2] += (-0.04, 0.045)      # 6 cm across the table
        world.data.qvel[:] = 0.0
        mujoco.mj_forward(world.model, world.data)
        return motion
    monkeypatch.setattr(use.arm, "move_joints_clear", nudged)
    result = run(use, "insertInTo", "knife", None, ("cup", "containingPart"))
    assert np.linalg.norm(world.object_pose("cup")[0][:2] - start[:2]) > 0.05
    assert result.success, result.reason
    tip = P.points_of(world.model, world.data, world.part_geoms("knife"))
    assert L.inside_cavity(world, ("cup", "containingPart"), [tip[tip[:, 2].argmin()]])[0]


# --- SPEC §4 multi-object rows, end to end ------------------------------------------------

def step(action, obj, part, target=None):
    return {"action": action, "object": obj, "part": part,
            "target": None if target is None else {"object": target[0], "part": target[1]}}


# SPEC §4's expected sequences (E3 targets) of the multi-object rows, and single-object
# rows the arm cannot do alone.
ROWS = {
    "knife+table:use": [step("grasp", "knife", "holdingPart"),
                        step("cutWith", "knife", "cuttingPart", ("table", "supportingPart"))],
    "bottle+mug:pourOut": [step("grasp", "bottle", "holdingPart"),
                           step("pourWith", "bottle", "containingPart",
                                ("mug", "containingPart"))],
    "bottle+mug:insertIn": [step("grasp", "bottle", "holdingPart"),
                            step("insertInTo", "bottle", None, ("mug", "containingPart"))],
    "mug:pourIn": [step("pourWith", "mug", "containingPart")],
    "mug:pourOut": [step("grasp", "mug", "holdingPart"), step("pourWith", "mug", "containingPart")],
}
LIQUID = {"bottle+mug:pourOut": {"bottle": 12}}


@pytest.mark.parametrize("key,seed", [("knife+table:use", 0), ("bottle+mug:insertIn", 0)])
def test_spec_rows_run_end_to_end_through_the_executor(key, seed):
    objects, steps = tuple(key.split(":")[0].split("+")), ROWS[key]
    if key in LIQUID:
        world, liquids = L.build_world(objects, liquid=LIQUID[key], seed=seed)
    else:
        world, liquids = W.build_world(objects, seed=seed), {}
    results = E.Executor(world, seed=seed, liquids=liquids).run(steps)
    assert [r["action"] for r in results] == [s["action"] for s in steps]
    assert all(r["success"] for r in results), results


def test_rows_the_arm_cannot_do_alone_are_named_with_the_reason():
    assert "without grasping it" in evaluate._not_alone(E.parse_steps(ROWS["mug:pourIn"]))
    assert "names no receiving container" in evaluate._not_alone(E.parse_steps(ROWS["mug:pourOut"]))
    assert evaluate._not_alone(E.parse_steps(ROWS["knife+table:use"])) is None


def test_robot_eval_counts_tool_use_trials_per_entry():
    report = evaluate.run(trials=2, seed=0, primitives=("insertInTo",))
    insert = report["primitives"]["insertInTo"]
    assert insert["trials"] == 2 and insert.get("setup_failures", 0) == 0
    assert set(insert["by_target"]) == {"bottle->mug", "bottle->bowl"}
    assert insert["successes"] == 2, insert["failures"]
