"""Rendered views of the robot world: exact labels, seeded pixels, the spot on its object."""
import numpy as np
import pytest

from perception.labels import LabelSpace
from perception.synth import SceneRenderer, SynthConfig, fixed_objects, render_scenes

SMALL = SynthConfig(height=64, width=80, views_per_scene=2, min_objects=2, max_objects=3)


@pytest.fixture(scope="module")
def labels():
    return LabelSpace.from_world_assets()


@pytest.fixture(scope="module")
def views(labels):
    return list(render_scenes([11, 12], labels, SMALL))


def test_label_space_comes_from_the_world_assets(labels):
    from robot.world import available_objects

    catalogue = available_objects()
    assert set(labels.objects) == set(catalogue)
    assert set(labels.parts) == {p for a in catalogue.values() for p in a.parts}


def test_views_have_frame_shapes_and_types(views):
    assert len(views) == 4
    for v in views:
        assert v.rgb.shape == (64, 80, 3) and v.rgb.dtype == np.uint8
        assert v.objects.shape == v.parts.shape == (64, 80)


def test_part_pixels_lie_on_objects_that_have_that_part(views, labels):
    from robot.world import available_objects

    catalogue = available_objects()
    for v in views:
        assert not np.any((v.parts > 0) & (v.objects == 0))
        for o, p in set(zip(v.objects[v.parts > 0].tolist(), v.parts[v.parts > 0].tolist())):
            assert labels.part_name(p) in catalogue[labels.object_name(o)].parts
        present = {labels.object_name(k) for k in np.unique(v.objects) if k}
        assert present <= set(v.scene_objects)


def test_every_scene_holds_the_fixed_table(views, labels):
    fixed = fixed_objects(labels)
    assert fixed, "the world has a fixed work table"
    for v in views:
        assert set(fixed) <= set(v.scene_objects)


def test_same_seed_same_pixels(labels):
    a = next(iter(render_scenes([5], labels, SMALL)))
    b = next(iter(render_scenes([5], labels, SMALL)))
    c = next(iter(render_scenes([6], labels, SMALL)))
    assert np.array_equal(a.rgb, b.rgb) and np.array_equal(a.parts, b.parts)
    assert not np.array_equal(a.rgb, c.rgb)


def test_spot_on_pointed_object(labels):
    from robot.world import build_world

    config = SynthConfig(height=64, width=80, p_no_spot=0.0, p_background_spot=0.0)
    world = build_world(("table", "mug", "knife"), seed=3, arm=False)
    rng = np.random.default_rng(0)
    with SceneRenderer(world, labels, config) as renderer:
        for _ in range(3):
            v = renderer.render_view(rng)
            assert v.pointed is not None and v.spot is not None
            x, y = v.spot
            assert labels.object_name(int(v.objects[int(round(y)), int(round(x))])) == v.pointed


def test_laser_frames_aim_at_each_target_in_turn(labels):
    from perception.errors import PerceptionError
    from robot.world import build_world
    from perception.synth import SceneRenderer, laser_frames

    config = SynthConfig(height=96, width=120)
    world = build_world(("table", "mug", "bottle"), seed=2, arm=False)
    frames = laser_frames(world, ["mug", "table"], seed=1, frames_per_target=3, labels=labels,
                          config=config)
    assert len(frames) == 6 and frames[0].shape == (96, 120, 3)
    with SceneRenderer(world, labels, config) as r:
        clean, objects, _ = r.render_as_built()
    # The brightest change from the clean view (the spot) lies on the aimed object.
    for frame, target in zip(frames[::3], ["mug", "table"]):
        diff = frame.astype(int).sum(axis=2) - clean.astype(int).sum(axis=2)
        y, x = np.unravel_index(np.argmax(diff), diff.shape)
        assert labels.object_name(int(objects[y, x])) == target
    with pytest.raises(PerceptionError, match="knife"):
        laser_frames(world, ["knife"], labels=labels, config=config)


def test_scenes_with_the_arm_label_it_background(labels):
    """A share of the scenes holds the Jaco (the demo's camera sees it); its pixels are
    background, and the objects keep their labels."""
    import mujoco

    from perception.synth import build_scene_world
    from robot.world import ARM_PREFIX, build_world

    with_arm = SynthConfig(height=64, width=80, views_per_scene=1, p_arm=1.0)
    world = build_scene_world(build_world, ("table", "mug"), 3, 1, arm=True)
    assert world.arm
    with SceneRenderer(world, labels, with_arm) as renderer:
        rgb, objects, parts = renderer.render_as_built()
        seg = renderer._renderer
        seg.enable_segmentation_rendering()
        seg.update_scene(world.data, with_arm.camera)
        ids = seg.render()[..., 0]
        seg.disable_segmentation_rendering()
    names = [mujoco.mj_id2name(world.model, mujoco.mjtObj.mjOBJ_GEOM, g) or ""
             for g in range(world.model.ngeom)]
    arm_geoms = [g for g, name in enumerate(names) if name.startswith(ARM_PREFIX)]
    on_arm = np.isin(ids, arm_geoms)
    assert on_arm.any() and (objects[on_arm] == 0).all() and (parts[on_arm] == 0).all()
    assert {labels.object_index(o) for o in ("table", "mug")} <= set(np.unique(objects))
    assert all(v.rgb.shape == (64, 80, 3) for v in render_scenes([5], labels, with_arm))


def test_the_visible_share_of_an_object_counts_what_hides_it(labels):
    """The cup of this staging stands behind the parked arm: a fifth of it shows. Its whole
    silhouette is re-derived from a world that holds the cup alone at the same pose."""
    import math

    from intent.harness import chain
    from perception.synth import visible_fractions
    from robot.world import build_world

    world, _ = chain.build_world(["cup"], ["mug", "bowl"], 6401)
    rgba = world.model.geom_rgba.copy()
    config = SynthConfig()
    share = visible_fractions(world, ["cup"], labels, config)["cup"]
    assert (world.model.geom_rgba == rgba).all()               # the colours as built
    with SceneRenderer(world, labels, config) as renderer:
        seen = int((renderer.render_as_built()[1] == labels.object_index("cup")).sum())
    pos, rot = world.object_pose("cup")
    alone = build_world(("cup",), seed=0, arm=False,
                        placements={"cup": (pos[0], pos[1], math.atan2(rot[1, 0], rot[0, 0]))})
    with SceneRenderer(alone, labels, config) as renderer:
        whole = int((renderer.render_as_built()[1] == labels.object_index("cup")).sum())
    assert whole > 4 * seen > 0
    assert share == pytest.approx(seen / whole, abs=0.02) and share < 0.5
    # the same cup where nothing stands before it
    free, _ = chain.build_world(["cup"], ["mug", "bowl"], 6400)
    assert visible_fractions(free, ["cup"], labels, config)["cup"] > 0.99


def test_the_user_aims_at_the_clearest_part_of_what_they_see():
    from perception.synth import aim_point
    # The table with a knife lying near its middle: the aim keeps off the knife and the
    # table's edges, where the free table is widest.
    table = np.ones((60, 80), bool)
    table[28:31, 30:60] = False                   # the knife, a hole in the table's mask
    x, y = aim_point(table)
    assert table[int(y), int(x)]
    hole = np.argwhere(~table)
    assert np.min(np.hypot(hole[:, 0] - y, hole[:, 1] - x)) >= 10
    # A thin tool half hidden: a 1 px sliver out from behind a cup and a 4 px wide
    # stretch; the aim is in the middle of the wide stretch, not on the sliver.
    tool = np.zeros((40, 60), bool)
    tool[20, 5:40] = True                         # the sliver
    tool[18:22, 40:50] = True                     # the stretch in full view
    x, y = aim_point(tool)
    assert 41 <= x <= 48 and 19 <= y <= 20         # 2 px from every edge
    # A ring (a bowl seen from above): a point of the ring itself.
    yy, xx = np.mgrid[:41, :41]
    ring = (np.hypot(yy - 20, xx - 20) > 10) & (np.hypot(yy - 20, xx - 20) < 15)
    x, y = aim_point(ring)
    assert ring[int(y), int(x)]
