"""Synthetic training and evaluation scenes rendered from the robot's MuJoCo world.

A *scene* is one world (:func:`robot.world.build_world`, without the arm) holding the work
table and a few objects at seeded placements; a *view* is one rendering of it from a
jittered ``user_view`` camera under random light and colours. MuJoCo's segmentation
rendering gives, per pixel, the geom id; the world maps geom ids to ``(object, part)``, so
every pixel's object and functional-part label is exact. A laser spot
(:mod:`perception.spot`) is composited on top: on a visible object, off any object, or
absent. Sensor noise comes last, so it also touches the spot.

Everything is a function of the seed: the same seed gives the same pixels.

Randomised per view: camera position (±4 cm), look-at point (±5 cm), roll and field of
view (36–48°); light intensities and directions, headlight ambient and specular; colours (per object: the asset's colours with
hue/brightness jitter, one random colour for the whole object, or a random colour per part;
table top and floor random); Gaussian sensor noise, brightness and contrast.
"""
from __future__ import annotations

import colorsys
from dataclasses import dataclass, field

import numpy as np

from perception.labels import LabelSpace
from perception.spot import SpotStyle, draw_spot, wobble_path

CAMERA = "user_view"
#: px (height, width) of the user's camera: the one place its resolution is set. Everything
#: that renders the user's view (the demo, the evaluations, a simulated camera) renders it
#: through :class:`SynthConfig` / :func:`laser_frames`, whose defaults these are. At 240×192
#: a toothbrush lying on the table is a few pixels wide and a knife's blade one to three.
USER_VIEW_SIZE = (192, 240)
#: px: the frame height the pixel sizes of the laser's wobble and the minimum object sizes
#: below are given for (they scale with the frame; a laser spot's own size does not)
REFERENCE_HEIGHT = 192


@dataclass(frozen=True)
class SynthConfig:
    """What the generator draws: frame size, objects per scene, spot frequencies."""

    height: int = USER_VIEW_SIZE[0]
    width: int = USER_VIEW_SIZE[1]
    camera: str = CAMERA
    min_objects: int = 2            # movable objects besides the work table
    max_objects: int = 5
    views_per_scene: int = 3        # renderings of one built world (cheaper than rebuilding)
    p_no_spot: float = 0.08
    p_background_spot: float = 0.08
    min_target_px: int = 25         # a visible object covers at least this many reference px
    fovy: tuple[float, float] = (36.0, 48.0)
    spot_core_px: tuple[float, float] = (1.8, 3.2)   # laser core radius range (pixels)
    # The Jaco (home pose, labelled background) stands in this share of the scenes: the demo's
    # camera sees it beside the objects, and a network that never saw it names parts of it.
    p_arm: float = 0.35

    @property
    def scale(self) -> float:
        """Frame pixels per pixel of a frame ``REFERENCE_HEIGHT`` high (the field of view is
        vertical, so the height fixes the pixels per degree): a hand's wobble, the size of an
        object in view and the like scale by it."""
        return self.height / REFERENCE_HEIGHT

    def scaled_px(self, area_px: float) -> int:
        """An area given in pixels of the reference frame, in this frame's pixels."""
        return int(round(area_px * self.scale ** 2))


@dataclass(frozen=True)
class Jitter:
    """How far a randomised view departs from the world as built (:meth:`SceneRenderer.
    render_clean`). The defaults are the random views'; :data:`NEAR_BUILT` keeps close to
    the demo's own camera, light and colours."""

    aim_sigma: float = 0.05         # m: the camera's look-at point on the table
    eye_sigma: float = 0.04         # m: the camera's position
    roll_sigma: float = 0.03        # rad
    fovy_spread: float | None = None   # deg about the camera's own fovy; None: SynthConfig.fovy
    colour_modes: tuple[float, float, float] = (0.5, 0.3, 0.2)   # asset colours jittered /
    #                                   one random colour per object / a random colour per part
    p_scenery_colour: float = 1.0   # table top and floor get random colours


#: Views near the demo's: its camera within 2 cm and 3°, mostly the assets' own colours.
NEAR_BUILT = Jitter(aim_sigma=0.02, eye_sigma=0.02, roll_sigma=0.01, fovy_spread=3.0,
                    colour_modes=(0.8, 0.1, 0.1), p_scenery_colour=0.5)


@dataclass
class View:
    """One labelled rendering: RGB, per-pixel object/part class, and the laser ground truth."""

    rgb: np.ndarray                   # H×W×3 uint8, spot and noise included
    clean: np.ndarray                 # H×W×3 uint8 before the spot and noise
    objects: np.ndarray               # H×W uint8 object class (0 = background)
    parts: np.ndarray                 # H×W uint8 part class (0 = none)
    scene_objects: tuple[str, ...]    # what the world holds (the table included)
    spot: tuple[float, float] | None = None   # (x, y) of the drawn spot
    spot_style: SpotStyle | None = None
    pointed: str | None = None        # the object under the spot (None: no spot / background)
    seed: int = 0
    noise_sigma: float = 0.0
    meta: dict = field(default_factory=dict)


class SceneRenderer:
    """Renders labelled views of one world; owns an offscreen MuJoCo renderer (close it)."""

    def __init__(self, world, labels: LabelSpace, config: SynthConfig):
        import mujoco

        self.world, self.labels, self.config = world, labels, config
        model = world.model
        if config.camera not in world.camera_names:
            from perception.errors import PerceptionError
            raise PerceptionError(f"the world has no camera '{config.camera}' "
                                  f"(has {', '.join(world.camera_names)})")
        self._renderer = mujoco.Renderer(model, config.height, config.width)
        # geom id → (object class, part class), as lookup tables for the segmentation ids.
        self._geom_object = np.zeros(model.ngeom + 1, np.uint8)
        self._geom_part = np.zeros(model.ngeom + 1, np.uint8)
        self._object_geoms: dict[str, list[int]] = {}
        for gid in range(model.ngeom):
            label = world.geom_label(gid)
            if label is None:
                continue
            obj, part = label
            if obj not in labels.objects:
                continue  # an asset the model was not trained on: background to it
            self._geom_object[gid] = labels.object_index(obj)
            self._geom_part[gid] = labels.part_index(part) if part in labels.parts else 0
            self._object_geoms.setdefault(obj, []).append(gid)
        cam = model.camera(config.camera).id
        self._cam = cam
        self._cam0 = (model.cam_pos[cam].copy(), model.cam_quat[cam].copy(), float(model.cam_fovy[cam]))
        self._rgba0 = model.geom_rgba.copy()
        self._light0 = (model.light_diffuse.copy(), model.light_dir.copy(), model.light_pos.copy())
        self._ambient0 = model.vis.headlight.ambient.copy()
        self._specular0 = model.vis.headlight.specular.copy()
        self._floor = [g for g in range(model.ngeom) if model.geom(g).name == "floor"]
        self._table = [g for g in range(model.ngeom)
                       if world.geom_label(g) is None and "/" in model.geom(g).name]
        from robot.world import work_table
        self._table_name = work_table().name   # its asset, not a name written here

    def close(self) -> None:
        """Free the renderer and leave the world's camera, light and colours as built."""
        self._restore()
        self._renderer.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # --- randomisation ------------------------------------------------------------------
    def _randomise(self, rng: np.random.Generator, jitter: Jitter = Jitter()) -> None:
        import mujoco

        model, cfg = self.world.model, self.config
        pos0, quat0, fovy0 = self._cam0
        # Camera: move the eye, then re-aim at a jittered point on the table.
        rot0 = np.zeros(9)
        mujoco.mju_quat2Mat(rot0, quat0)
        rot0 = rot0.reshape(3, 3)
        forward0 = -rot0[:, 2]
        # the original aim: where the optical axis meets the table-top height
        z_top = float(self.world.table_top_z)
        t_hit = (z_top - pos0[2]) / forward0[2] if abs(forward0[2]) > 1e-6 else 1.0
        target = pos0 + t_hit * forward0 + np.r_[rng.normal(0, jitter.aim_sigma, 2), 0.0]
        eye = pos0 + rng.normal(0, jitter.eye_sigma, 3)
        model.cam_pos[self._cam] = eye
        model.cam_quat[self._cam] = _look_at_quat(eye, target, rng.normal(0, jitter.roll_sigma))
        fovy = cfg.fovy if jitter.fovy_spread is None else (fovy0 - jitter.fovy_spread,
                                                            fovy0 + jitter.fovy_spread)
        model.cam_fovy[self._cam] = rng.uniform(*fovy)
        # Light.
        diffuse0, dir0, lpos0 = self._light0
        model.light_diffuse[:] = diffuse0 * rng.uniform(0.45, 1.15, (len(diffuse0), 1))
        model.light_dir[:] = dir0 + rng.normal(0, 0.25, dir0.shape)
        model.light_pos[:] = lpos0 + rng.normal(0, 0.3, lpos0.shape)
        model.vis.headlight.ambient[:] = np.clip(self._ambient0 + rng.uniform(-0.05, 0.25), 0, 1)
        # The headlight sits at the camera, so its highlights face the camera on every object;
        # MuJoCo's default (0.5) makes each object's highlight a white dot, brighter than a
        # real room's diffuse light would.
        model.vis.headlight.specular[:] = rng.uniform(0.0, 0.25)
        # Colours.
        rgba = self._rgba0.copy()
        for gids in self._object_geoms.values():
            mode = rng.choice(3, p=jitter.colour_modes)
            if mode == 0:      # the asset's colours, jittered together
                dh, ds, dv = rng.normal(0, 0.06), rng.normal(0, 0.15), rng.normal(0, 0.15)
                for g in gids:
                    rgba[g, :3] = _jitter_hsv(rgba[g, :3], dh, ds, dv)
            elif mode == 1:    # one colour for the whole object
                c = _random_colour(rng)
                rgba[gids, :3] = c
            else:              # a colour per part (class-wise)
                by_part: dict[int, np.ndarray] = {}
                for g in gids:
                    p = int(self._geom_part[g])
                    if p not in by_part:
                        by_part[p] = _random_colour(rng)
                    rgba[g, :3] = by_part[p]
        if jitter.p_scenery_colour >= 1.0 or rng.random() < jitter.p_scenery_colour:
            for g in self._floor:
                rgba[g, :3] = _random_colour(rng, v=(0.3, 0.8))
            table_colour = _random_colour(rng, s=(0.0, 0.5), v=(0.4, 0.9))
            table_geoms = list(self._table) + self._object_geoms.get(self._table_name, [])
            for g in table_geoms:
                if self._geom_part[g] or g in self._table:
                    rgba[g, :3] = table_colour
        model.geom_rgba[:] = rgba

    # --- rendering ----------------------------------------------------------------------
    def render_clean(self, rng: np.random.Generator, jitter: Jitter = Jitter()
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(RGB, object classes, part classes) of one randomised view, no spot, no noise."""
        self._randomise(rng, jitter)
        return self._render()

    def visible_fractions(self, names) -> dict[str, float]:
        """{name: how much of the object the camera sees as built}: its pixels in the view over
        its pixels with every other geom (the arm, the other objects, the table) hidden. The
        label maps only (no colour render); the view as built once for all ``names``."""
        from perception.errors import PerceptionError

        model = self.world.model
        for name in names:
            if not self._object_geoms.get(name):
                raise PerceptionError(f"'{name}' is not an object of this world's label space")
        self._restore()
        built = self._render(colour=False)[1]
        out = {}
        try:
            for name in names:
                index = self.labels.object_index(name)
                alone = np.zeros(model.ngeom, bool)
                alone[self._object_geoms[name]] = True
                model.geom_rgba[~alone, 3] = 0.0      # alpha 0: not drawn, in segmentation too
                whole = int((self._render(colour=False)[1] == index).sum())
                model.geom_rgba[:] = self._rgba0
                out[name] = int((built == index).sum()) / whole if whole else 0.0
        finally:
            model.geom_rgba[:] = self._rgba0
        return out

    def render_as_built(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(RGB, object classes, part classes) with the world's own camera, light and colours."""
        self._restore()
        return self._render()

    def _restore(self) -> None:
        """Undo :meth:`_randomise`: the world's own camera, light and colours."""
        model = self.world.model
        pos0, quat0, fovy0 = self._cam0
        model.cam_pos[self._cam], model.cam_quat[self._cam] = pos0, quat0
        model.cam_fovy[self._cam] = fovy0
        model.light_diffuse[:], model.light_dir[:], model.light_pos[:] = self._light0
        model.vis.headlight.ambient[:] = self._ambient0
        model.vis.headlight.specular[:] = self._specular0
        model.geom_rgba[:] = self._rgba0

    def _render(self, colour: bool = True) -> tuple[np.ndarray | None, np.ndarray, np.ndarray]:
        """(RGB or None without ``colour``, object classes, part classes) of the view now."""
        import mujoco

        r = self._renderer
        rgb = None
        if colour:
            r.update_scene(self.world.data, self.config.camera)
            rgb = r.render().copy()
        r.enable_segmentation_rendering()
        try:
            r.update_scene(self.world.data, self.config.camera)
            seg = r.render()
        finally:
            r.disable_segmentation_rendering()
        ids, kinds = seg[..., 0], seg[..., 1]
        # int(): comparing an array with the enum object itself goes pixel by pixel in Python
        is_geom = (kinds == int(mujoco.mjtObj.mjOBJ_GEOM)) & (ids >= 0)
        gid = np.where(is_geom, ids, self.world.model.ngeom)   # the extra slot maps to 0
        return rgb, self._geom_object[gid], self._geom_part[gid]

    def render_view(self, rng: np.random.Generator, seed: int = 0) -> View:
        """A randomised view with a laser spot drawn per :class:`SynthConfig`, plus noise."""
        rgb, obj, part = self.render_clean(rng)
        view = View(rgb=rgb, clean=rgb, objects=obj, parts=part,
                    scene_objects=tuple(self.world.objects), seed=seed)
        u = rng.random()
        if u < self.config.p_no_spot:
            pass
        elif u < self.config.p_no_spot + self.config.p_background_spot:
            place_spot(view, rng, self.labels, self.config, on_object=False)
        else:
            place_spot(view, rng, self.labels, self.config, on_object=True)
        view.noise_sigma = float(rng.uniform(0.0, 6.0))
        view.rgb = add_sensor_noise(view.rgb, rng, view.noise_sigma)
        return view


def place_spot(view: View, rng: np.random.Generator, labels: LabelSpace, config: SynthConfig,
               on_object: bool, target: str | None = None) -> None:
    """Choose a spot position (on a visible object, or on background) and draw it on ``view``.

    On an object, the spot lands inside the object's mask eroded by the spot's core radius,
    so the whole core lies on it; ``target`` names the object (default: a random visible one).
    If nothing qualifies the view keeps no spot.
    """
    import cv2

    style = SpotStyle.random(rng, config.spot_core_px)
    margin = int(np.ceil(style.core_radius)) + 1
    kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * margin + 1, 2 * margin + 1))
    if on_object:
        counts = np.bincount(view.objects.ravel(), minlength=len(labels.objects) + 1)
        visible = [k for k in range(1, len(counts)) if counts[k] >= config.scaled_px(config.min_target_px)]
        if target is not None:
            visible = [k for k in visible if labels.object_name(k) == target]
        rng.shuffle(visible)
        for k in visible:
            mask = cv2.erode((view.objects == k).astype(np.uint8), kernel)
            ys, xs = np.nonzero(mask)
            if len(xs):
                i = rng.integers(len(xs))
                centre = (xs[i] + rng.uniform(-0.4, 0.4), ys[i] + rng.uniform(-0.4, 0.4))
                view.spot, view.spot_style, view.pointed = centre, style, labels.object_name(k)
                view.rgb = draw_spot(view.rgb, centre, style)
                return
        return
    # Off any object: background pixels far enough from every object that the core misses it.
    fg = (view.objects > 0).astype(np.uint8)
    bg = cv2.erode(1 - fg, kernel)
    h, w = bg.shape
    bg[:margin + 2], bg[h - margin - 2:], bg[:, :margin + 2], bg[:, w - margin - 2:] = 0, 0, 0, 0
    ys, xs = np.nonzero(bg)
    if len(xs):
        i = rng.integers(len(xs))
        centre = (float(xs[i]), float(ys[i]))
        view.spot, view.spot_style, view.pointed = centre, style, None
        view.rgb = draw_spot(view.rgb, centre, style)


def laser_frames(world, targets, seed: int = 0, frames_per_target: int = 8,
                 labels: LabelSpace | None = None, config: SynthConfig = SynthConfig(),
                 randomise: bool = False, attempt: int = 0) -> list[np.ndarray]:
    """Camera frames of ``world`` while a user dwells the laser on each of ``targets`` in turn.

    For a demo or an experiment on a world built elsewhere (e.g. with the arm): the view is
    rendered once (the world's own colours and camera unless ``randomise``), then each target
    gets ``frames_per_target`` frames of a wobbling spot aimed at the middle of what the user
    sees of it most clearly (:func:`aim_point`). A target that is not visible raises
    PerceptionError naming it. ``attempt`` > 0 is the user pointing again: the same view,
    another wobble of the hand.
    """
    from perception.errors import PerceptionError

    labels = labels or LabelSpace.from_world_assets()
    rng = np.random.default_rng([int(seed), 23] + ([int(attempt)] if attempt else []))
    with SceneRenderer(world, labels, config) as renderer:
        if randomise:
            clean, objects, _ = renderer.render_clean(rng)
        else:
            clean, objects, _ = renderer.render_as_built()
    aims = []
    for target in targets:
        mask = objects == labels.object_index(target)
        if mask.sum() < config.scaled_px(config.min_target_px):
            raise PerceptionError(f"'{target}' is not visible from camera '{config.camera}'")
        aims.append(aim_point(mask))
    return _dwell_frames(clean, aims, frames_per_target, rng, config)


def visible_fractions(world, names, labels: LabelSpace | None = None,
                      config: SynthConfig = SynthConfig()) -> dict[str, float]:
    """{name: the share of the object the world's camera sees} (:meth:`SceneRenderer.
    visible_fractions`): what stands in front of it — the arm, another object — hides the rest."""
    labels = labels or LabelSpace.from_world_assets()
    with SceneRenderer(world, labels, config) as renderer:
        return renderer.visible_fractions(list(names))


def laser_frames_at(world, points, seed: int = 0, frames_per_target: int = 8,
                    labels: LabelSpace | None = None, config: SynthConfig = SynthConfig(),
                    attempt: int = 0) -> list[np.ndarray]:
    """Camera frames of ``world`` (its own camera, light and colours) while a user dwells the
    laser on each image point ``(x, y)`` of ``points`` in turn: a pointing at a place in the
    view rather than at a named object (a click on a picture of the view stands in for the
    laser). Points are pixels of a ``config.height`` × ``config.width`` frame; one outside it
    raises PerceptionError. The same hand wobble and sensor noise as :func:`laser_frames`.
    """
    from perception.errors import PerceptionError

    aims = []
    for x, y in points:
        if not (0.0 <= float(x) < config.width and 0.0 <= float(y) < config.height):
            raise PerceptionError(f"point ({float(x):g}, {float(y):g}) is outside the "
                                  f"{config.width}x{config.height} view")
        aims.append((float(x), float(y)))
    labels = labels or LabelSpace.from_world_assets()
    rng = np.random.default_rng([int(seed), 29] + ([int(attempt)] if attempt else []))
    with SceneRenderer(world, labels, config) as renderer:
        clean, _, _ = renderer.render_as_built()
    return _dwell_frames(clean, aims, frames_per_target, rng, config)


def _dwell_frames(clean: np.ndarray, aims, frames_per_target: int, rng: np.random.Generator,
                  config: SynthConfig) -> list[np.ndarray]:
    """``frames_per_target`` noisy frames of a spot wobbling about each aim of ``aims``."""
    style = demo_spot_style(config)
    frames = []
    for aim in aims:
        for p in wobble_path(aim, frames_per_target, rng, sigma=0.8 * config.scale,
                             jerk_p=0.0):
            frames.append(add_sensor_noise(draw_spot(clean, tuple(p), style), rng, 2.0))
    return frames


def demo_spot_style(config: SynthConfig) -> SpotStyle:
    """The spot :func:`laser_frames` draws (the sensor's look: the same pixels at any
    resolution)."""
    return SpotStyle("red", float(np.mean(config.spot_core_px)), 4.5, 0.85, 0.8)


def median_aim_point(mask: np.ndarray) -> tuple[float, float]:
    """The visible pixel of ``mask`` nearest its median point (inside the object even for a
    ring): where the staged training views of :mod:`perception.staged_views` centre the
    spot."""
    ys, xs = np.nonzero(mask)
    return _nearest_median(xs, ys, np.arange(len(xs)))


def aim_point(mask: np.ndarray) -> tuple[float, float]:
    """Where a user aims at an object of visible ``mask``: the middle of what they see of it
    most clearly — the visible pixel farthest from the mask's edge (where the background or
    whatever hides the object begins), of those the nearest the mask's median point. On a
    thin or half-hidden tool that is its widest visible stretch, on the table the free place
    farthest from what stands on it, on a ring (a bowl seen from above) a point of the ring."""
    import cv2

    ys, xs = np.nonzero(mask)
    depth = cv2.distanceTransform(np.pad(mask.astype(np.uint8), 1), cv2.DIST_L2,
                                  cv2.DIST_MASK_5)[1:-1, 1:-1][ys, xs]
    return _nearest_median(xs, ys, np.flatnonzero(depth >= depth.max()))


def _nearest_median(xs, ys, among) -> tuple[float, float]:
    """Of the mask's pixels ``(xs, ys)``, the one of indices ``among`` nearest the mask's
    median point."""
    mx, my = np.median(xs), np.median(ys)
    k = among[int(np.argmin((xs[among] - mx) ** 2 + (ys[among] - my) ** 2))]
    return float(xs[k]), float(ys[k])


def add_sensor_noise(rgb: np.ndarray, rng: np.random.Generator, sigma: float) -> np.ndarray:
    """Gaussian pixel noise of ``sigma`` (0–255 units) with a small gain/offset jitter."""
    gain = rng.uniform(0.85, 1.15)
    offset = rng.uniform(-12, 12)
    noisy = rgb.astype(np.float32) * gain + offset + rng.normal(0, sigma, rgb.shape)
    return np.clip(noisy, 0, 255).astype(np.uint8)


def random_objects(rng: np.random.Generator, labels: LabelSpace, config: SynthConfig,
                   fixed: tuple[str, ...] = ()) -> tuple[str, ...]:
    """The objects of one scene: the ``fixed`` ones (e.g. the work table) plus a random few."""
    pool = [o for o in labels.objects if o not in fixed]
    k = int(rng.integers(config.min_objects, config.max_objects + 1))
    chosen = rng.choice(len(pool), size=min(k, len(pool)), replace=False)
    return tuple(fixed) + tuple(pool[i] for i in sorted(chosen))


def fixed_objects(labels: LabelSpace) -> tuple[str, ...]:
    """Objects every scene holds: those the world builds whatever is asked (the work table)."""
    from robot.world import available_objects

    catalogue = available_objects()
    return tuple(o for o in labels.objects if o in catalogue and catalogue[o].placement == "fixed")


def render_scenes(seeds, labels: LabelSpace, config: SynthConfig = SynthConfig(),
                  progress=None):
    """Yield :class:`View` s: ``config.views_per_scene`` per seed, each scene its own world.

    A seed fixes the objects, their placements and every random choice of its views.
    """
    from robot.world import build_world

    fixed = fixed_objects(labels)
    for n, seed in enumerate(seeds):
        rng = np.random.default_rng([int(seed), 7])
        objects = random_objects(rng, labels, config, fixed)
        arm = bool(rng.random() < config.p_arm)
        world = build_scene_world(build_world, objects, int(seed), len(fixed), arm=arm)
        with SceneRenderer(world, labels, config) as renderer:
            for v in range(config.views_per_scene):
                yield renderer.render_view(rng, seed=int(seed))
        if progress is not None:
            progress(n + 1)


def build_scene_world(build_world, objects: tuple[str, ...], seed: int, n_fixed: int,
                      arm: bool = False):
    """Build the world (with the Jaco if ``arm``); if the table has no room for them all,
    drop objects from the end.

    (The world builder's placement sampler refuses a crowded table; fewer objects is the
    deterministic answer, so a seed still names exactly one scene.)
    """
    from robot.errors import RobotError

    while True:
        try:
            return build_world(objects, seed=seed, arm=arm)
        except RobotError:
            if len(objects) <= n_fixed + 1:
                raise
            objects = objects[:-1]


# --- colour helpers ------------------------------------------------------------------------

def _jitter_hsv(rgb, dh: float, ds: float, dv: float) -> np.ndarray:
    h, s, v = colorsys.rgb_to_hsv(*np.clip(rgb, 0, 1))
    return np.array(colorsys.hsv_to_rgb((h + dh) % 1.0, float(np.clip(s + ds, 0, 1)),
                                        float(np.clip(v + dv, 0.05, 1))))


def _random_colour(rng: np.random.Generator, s=(0.0, 1.0), v=(0.15, 0.95)) -> np.ndarray:
    return np.array(colorsys.hsv_to_rgb(rng.random(), rng.uniform(*s), rng.uniform(*v)))


def _look_at_quat(eye, target, roll: float = 0.0) -> np.ndarray:
    """Quaternion of a MuJoCo camera at ``eye`` looking at ``target`` (world z up), rolled.

    A MuJoCo camera looks along its −z axis with +y up: the rotation's columns are
    (right, up, −forward).
    """
    import mujoco

    forward = np.asarray(target, float) - np.asarray(eye, float)
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= max(np.linalg.norm(right), 1e-9)
    up = np.cross(right, forward)
    c, s = np.cos(roll), np.sin(roll)
    right, up = c * right + s * up, -s * right + c * up
    mat = np.column_stack([right, up, -forward])
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, mat.flatten())
    return quat
