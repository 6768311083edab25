"""The MuJoCo world: composition, labels, placements (SPEC §10)."""
import math

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

from robot.errors import RobotError  # noqa: E402
from robot import world as W  # noqa: E402

# SPEC §2's default parts; the assets must declare exactly these.
SPEC_PARTS = {
    "chair": {"supportingPart"}, "table": {"supportingPart"},
    "remote": {"holdingPart", "buttonPart"}, "switch": {"buttonPart"},
    "cup": {"containingPart"}, "bowl": {"containingPart"}, "can": {"containingPart"},
    "mug": {"holdingPart", "containingPart"}, "bottle": {"holdingPart", "containingPart"},
    "knife": {"holdingPart", "cuttingPart"}, "scoop": {"holdingPart", "scoopingPart"},
    "toothbrush": {"holdingPart", "brushingPart"}, "hammer": {"holdingPart", "poundingPart"},
}


def test_every_spec_object_has_an_asset_with_its_parts():
    catalogue = W.available_objects()
    assert set(catalogue) == set(SPEC_PARTS)
    for name, asset in catalogue.items():
        assert set(asset.parts) == SPEC_PARTS[name], name


@pytest.mark.parametrize("name", sorted(SPEC_PARTS))
def test_each_object_alone_labels_its_parts_and_rests(name):
    world = W.build_world(objects=(name,), seed=3, arm=False)
    labelled = {world.geom_label(g) for g in range(world.model.ngeom)} - {None}
    assert {p for o, p in labelled if p} == SPEC_PARTS[name]
    assert {o for o, _ in labelled} == {name}
    body = world.object_body(name)
    start = world.data.xpos[body].copy()
    for _ in range(500):                      # 1 s: nothing falls through or flies off
        mujoco.mj_step(world.model, world.data)
    assert np.linalg.norm(world.data.xpos[body] - start) < 0.01


def test_full_world_has_arm_cameras_keyframe_and_unlabelled_robot():
    world = W.build_world(objects=("knife", "mug", "remote", "table"), seed=0, arm=True)
    m = world.model
    assert "user_view" in world.camera_names and len(world.camera_names) >= 3
    assert m.nkey == 1 and m.key(0).name == "home"
    for name, q in zip(W.ARM_JOINTS, W.HOME_QPOS):
        j = m.joint(name).id
        if m.jnt_limited[j]:
            assert m.jnt_range[j][0] < q < m.jnt_range[j][1]
    assert all(m.body_gravcomp[m.body(b).id] == 1 for b in (W.HAND_BODY, "jaco_b_3"))
    for i in range(m.nu):
        assert m.actuator_forcelimited[i] and m.actuator_forcerange[i][1] > 0
    hand = [g for g in range(m.ngeom) if m.geom(g).name.startswith(W.ARM_PREFIX)]
    assert hand and all(world.geom_label(g) is None for g in hand)
    assert world.geom_label(m.geom("table/supportingPart").id) == ("table", "supportingPart")
    assert world.geom_label(m.geom("table/leg1").id) == ("table", None)
    # Lights cast no shadows unless asked to.
    assert not any(m.light_castshadow)


def test_table_is_background_unless_requested():
    world = W.build_world(objects=("cup",), seed=0, arm=False)
    assert world.geom_label(world.model.geom("table/supportingPart").id) is None


def test_placements_are_seeded_random_and_apart():
    objs = ("knife", "mug", "remote", "switch")
    a = W.build_world(objects=objs, seed=7, arm=False)
    b = W.build_world(objects=objs, seed=7, arm=False)
    c = W.build_world(objects=objs, seed=8, arm=False)
    assert np.array_equal(a.data.qpos, b.data.qpos)
    assert not np.array_equal(a.data.qpos, c.data.qpos)
    xy = [a.data.xpos[a.object_body(o)][:2] for o in objs]
    for i in range(len(xy)):
        for j in range(i + 1, len(xy)):
            assert np.linalg.norm(xy[i] - xy[j]) > 0.08


def test_buttons_are_springs_that_return():
    world = W.build_world(objects=("remote", "switch"), seed=1, arm=False)
    m, d = world.model, world.data
    slides = [j for j in range(m.njnt) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_SLIDE]
    assert len(slides) == 3 and all(m.jnt_stiffness[j] > 0 for j in slides)
    adr = [m.jnt_qposadr[j] for j in slides]
    d.qpos[adr] = [m.jnt_range[j][0] for j in slides]   # fully pressed
    for _ in range(250):
        mujoco.mj_step(m, d)
    assert all(abs(d.qpos[a]) < 0.001 for a in adr)


def test_bad_object_lists_are_clear_errors():
    with pytest.raises(RobotError, match="no MJCF asset for object.*spaceship"):
        W.build_world(objects=("spaceship",))
    with pytest.raises(RobotError, match="twice"):
        W.build_world(objects=("cup", "cup"))
    world = W.build_world(objects=("cup",), arm=False)
    with pytest.raises(RobotError, match="no part 'cuttingPart'"):
        world.part_geoms("cup", "cuttingPart")


def test_look_at_points_the_camera_at_its_target():
    quat = W._look_at((1.0, 0.0, 1.0), (0.0, 0.0, 1.0))
    mat = np.zeros(9)
    mujoco.mju_quat2Mat(mat, np.array(quat))
    forward = -mat.reshape(3, 3)[:, 2]
    assert np.allclose(forward, [-1, 0, 0], atol=1e-9)
    assert math.isclose(mat.reshape(3, 3)[2, 1], 1.0, abs_tol=1e-9)   # camera up = world z


def test_a_firm_grip_runs_the_noslip_solver_inside_only():
    world = W.build_world(("cup",), seed=1, arm=False)
    assert world.model.opt.noslip_iterations == 0
    with world.firm_grip():
        assert world.model.opt.noslip_iterations == W.FIRM_GRIP_NOSLIP_ITERATIONS
    assert world.model.opt.noslip_iterations == 0
    with pytest.raises(ZeroDivisionError):
        with world.firm_grip():
            1 / 0
    assert world.model.opt.noslip_iterations == 0      # given back on the way out of an error
    world.model.opt.noslip_iterations = 7               # a model that asks for more keeps it
    with world.firm_grip():
        assert world.model.opt.noslip_iterations == 7
    assert world.model.opt.noslip_iterations == 7
