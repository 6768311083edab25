"""The simulated table the page drives in ``intent serve --sim``.

One :class:`SimTable` holds the MuJoCo world (the work table, the Jaco, the objects), the
perception networks and the arm's executor; one :class:`WorldThread` runs everything that
touches them. MuJoCo's offscreen (EGL) contexts belong to the thread that made them, and
the world may be changed by one thing at a time, so the server hands every simulation job
to that thread and never touches the world from a request.

What the page sees and does:

* the **camera view** — the seated user's camera (:data:`intent.harness.chain.CAMERA`)
  rendered at :attr:`SimTable.scale` times the size perception's frames have (the
  :class:`perception.synth.SynthConfig` the laser frames are rendered with), so a picture
  pixel ``(x, y)`` is the frame point ``((x + ½) / s − ½, (y + ½) / s − ½)``: the same
  camera and field of view at another resolution;
* a **click** on the view is the laser dwelling there: laser frames aimed at that point
  (:func:`perception.synth.laser_frames_at`) go through the same perception as the demo
  (:func:`intent.harness.chain.perceive` with a fresh perceiver), and what the perceiver
  selects is what the user pointed at, right or wrong;
* the selection is **outlined** and the parts the proposal acts on are **striped**, from the
  world's own segmentation of the view (which geoms are which object's which part);
* an **execution** runs the accepted steps one by one (:func:`intent.harness.chain.execute`)
  while a step hook of the arm renders the view every :data:`FRAME_EVERY_S` seconds of wall
  time, or less often when rendering is slow (MuJoCo renders on the CPU here): filming never
  takes more than :data:`FILM_SHARE` of the execution's wall time.
"""
from __future__ import annotations

import queue
import threading
import time
from concurrent.futures import Future
from typing import Callable, Sequence

import numpy as np

from intent.harness import chain

FRAME_EVERY_S = 0.2          # wall seconds between pictures of the arm at work: 5 a second,
FILM_SHARE = 0.25            # or fewer, so that filming takes at most this share of the wall time
MAX_SCALE = 2                # the view is at most 2x perception's frame (480x384 for 240x192)
OUTLINE_PX = 3               # selection outline width in picture pixels
SELECTION_RGB = (255, 212, 0)      # the selection's outline: amber, edged in black
PART_RGB = (255, 43, 214)          # the parts a proposal acts on: magenta stripes over them,
STRIPE_PX = 3                      # 3 px wide, so the part's own colour shows in between
LASER_RGB = (255, 40, 40)          # a ring where the user last pointed


class WorldThread:
    """One thread that runs every job on the simulated world, in the order given."""

    def __init__(self, name: str = "world"):
        self._jobs: queue.Queue = queue.Queue()
        self._thread = threading.Thread(target=self._loop, name=name, daemon=True)
        self._thread.start()

    def submit(self, fn: Callable, *args, **kwargs) -> Future:
        future: Future = Future()
        self._jobs.put((future, fn, args, kwargs))
        return future

    def call(self, fn: Callable, *args, **kwargs):
        """Run ``fn`` on the world thread and wait for its result (its exception re-raised)."""
        if threading.current_thread() is self._thread:
            return fn(*args, **kwargs)
        return self.submit(fn, *args, **kwargs).result()

    def stop(self) -> None:
        self._jobs.put(None)
        self._thread.join(timeout=30)

    def _loop(self) -> None:
        while True:
            job = self._jobs.get()
            if job is None:
                return
            future, fn, args, kwargs = job
            if not future.set_running_or_notify_cancel():
                continue
            try:
                future.set_result(fn(*args, **kwargs))
            except BaseException as exc:   # handed to the caller, who decides
                future.set_exception(exc)


class SimTable:
    """The world, perception and the arm of ``--sim`` (build and use on a WorldThread)."""

    def __init__(self, rulebase, objects: Sequence[str], seed: int = 0,
                 liquid: dict[str, int] | None = None, weights=None, threads: int = 1,
                 frames_per_target: int = chain.FRAMES_PER_TARGET):
        from perception.labels import LabelSpace
        from perception.predictor import Predictor
        from perception.synth import SynthConfig

        self.rulebase = rulebase
        self.objects = tuple(objects)
        self.seed = int(seed)
        self.liquid = dict(liquid or {})
        self.frames_per_target = int(frames_per_target)
        self.config = SynthConfig()        # the frames perception sees, as the demo renders them
        self.labels = LabelSpace.from_world_assets()
        self.predictor = Predictor(weights, threads=threads)
        self.pointings = 0                 # every pointing gets its own hand wobble
        self._renderer = None
        self._build()

    # --- the world -------------------------------------------------------------------
    def _build(self) -> None:
        from robot.executor import Executor

        if self._renderer is not None:
            self._renderer.close()
        self.world, self.liquids = chain.build_world(self.objects, (), self.seed, self.liquid)
        self.executor = Executor(self.world, seed=self.seed, liquids=self.liquids)
        model = self.world.model
        self.scale = max(1, min(MAX_SCALE, model.vis.global_.offwidth // self.config.width,
                                model.vis.global_.offheight // self.config.height))
        self.height, self.width = self.config.height * self.scale, self.config.width * self.scale
        import mujoco
        self._renderer = mujoco.Renderer(model, self.height, self.width)
        self._mujoco = mujoco

    def reset(self) -> None:
        """The table as built: objects back in place, the liquid back in its container, and
        the hand's wobbles drawn again from the first (a reset table replays the same)."""
        self.pointings = 0
        self._build()

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    # --- pointing ----------------------------------------------------------------------
    def to_frame(self, x: float, y: float) -> tuple[float, float]:
        """A picture pixel as a point of perception's frame (see the module docstring)."""
        s = self.scale
        return (x + 0.5) / s - 0.5, (y + 0.5) / s - 0.5

    def point_at(self, x: float, y: float, refused: Sequence[str] = ()) -> chain.Perception:
        """The laser dwelling at picture pixel ``(x, y)``, through perception; the object
        names the user ``refused`` (misread before) are never named."""
        from perception.synth import laser_frames_at

        self.pointings += 1
        frames = laser_frames_at(self.world, [self.to_frame(x, y)], seed=self.seed,
                                 frames_per_target=self.frames_per_target, labels=self.labels,
                                 config=self.config, attempt=self.pointings)
        return chain.perceive(frames, self._perceiver(refused))

    def point_at_objects(self, names: Sequence[str]) -> chain.Perception:
        """The laser dwelling on each named object in turn (as the demo), through perception."""
        self.pointings += 1
        frames = chain.laser_frames(self.world, list(names), seed=self.seed,
                                    frames_per_target=self.frames_per_target,
                                    attempt=self.pointings)
        return chain.perceive(frames, self._perceiver())

    def _perceiver(self, refused: Sequence[str] = ()):
        return chain.new_perceiver(self.rulebase, predictor=self.predictor, refused=refused)

    def object_pixel(self, name: str) -> tuple[int, int]:
        """The picture pixel nearest the middle of ``name``'s visible pixels (for scripts and
        tests that click an object as a person would: on it, not on its edge)."""
        mask = self._mask(self._segment(), self.world.part_geoms(name))
        ys, xs = np.nonzero(mask)
        if not len(xs):
            from perception.errors import PerceptionError
            raise PerceptionError(f"'{name}' is not visible in the camera view")
        k = int(np.argmin((xs - np.median(xs)) ** 2 + (ys - np.median(ys)) ** 2))
        return int(xs[k]), int(ys[k])

    # --- pictures ----------------------------------------------------------------------
    def picture(self, outline: Sequence[str] = (), parts: Sequence[tuple[str, str]] = (),
                laser: tuple[float, float] | None = None) -> np.ndarray:
        """The camera view (H×W×3 uint8) with ``outline`` objects outlined, ``parts``
        ``(object, part)`` striped and a ring at ``laser`` (a picture pixel)."""
        r = self._renderer
        r.update_scene(self.world.data, chain.CAMERA)
        rgb = r.render().copy()
        if outline or parts:
            seg = self._segment()
            part_mask = self._mask(seg, [g for o, p in parts if o in self.world.parts
                                         and p in self.world.parts[o]
                                         for g in self.world.part_geoms(o, p)])
            if part_mask.any():
                yy, xx = np.indices(part_mask.shape)
                rgb[part_mask & (((xx + yy) // STRIPE_PX) % 2 == 0)] = PART_RGB
            for name in outline:
                if name in self.world.parts:
                    _outline(rgb, self._mask(seg, self.world.part_geoms(name)))
        if laser is not None:
            _ring(rgb, laser, radius=4 * self.scale)
        return rgb

    def _segment(self) -> np.ndarray:
        r = self._renderer
        r.enable_segmentation_rendering()
        try:
            r.update_scene(self.world.data, chain.CAMERA)
            seg = r.render().copy()
        finally:
            r.disable_segmentation_rendering()
        return seg

    def _mask(self, seg: np.ndarray, geoms) -> np.ndarray:
        ids, kinds = seg[..., 0], seg[..., 1]
        is_geom = kinds == int(self._mujoco.mjtObj.mjOBJ_GEOM)
        return is_geom & np.isin(ids, np.asarray(list(geoms), dtype=ids.dtype))

    # --- execution ---------------------------------------------------------------------
    def execute(self, steps: list[dict], on_step: Callable, on_picture: Callable
                ) -> list[dict]:
        """Run ``steps`` on the arm; ``on_step(i, step, result)`` after each step that ran,
        ``on_picture(rgb)`` with the view at the start, after each step and during the
        motion (see the module docstring for how often)."""
        next_at = [0.0]

        def take() -> None:
            start = time.perf_counter()
            on_picture(self.picture())
            cost = time.perf_counter() - start
            next_at[0] = start + max(FRAME_EVERY_S, cost / FILM_SHARE)

        def film() -> None:
            if time.perf_counter() >= next_at[0]:
                take()

        def step_done(i, step, result) -> None:
            on_step(i, step, result)
            take()

        hooks = self.executor.arm.step_hooks
        take()
        hooks.append(film)
        try:
            results, _ = chain.execute(self.executor, steps, step_done)
        finally:
            hooks.remove(film)
        return results


def _outline(rgb: np.ndarray, mask: np.ndarray) -> None:
    """Draw an amber band round ``mask`` on ``rgb`` in place, edged in black inside and out,
    so it shows on light and dark surroundings alike; the object itself stays visible."""
    import cv2

    if not mask.any():
        return
    m = mask.astype(np.uint8)
    kernel = np.ones((3, 3), np.uint8)
    band = cv2.dilate(m, kernel, iterations=OUTLINE_PX).astype(bool)
    edge = cv2.dilate(m, kernel, iterations=OUTLINE_PX + 1).astype(bool)
    rim = mask & ~cv2.erode(m, kernel, iterations=1).astype(bool)
    rgb[edge & ~band] = 0
    rgb[rim] = 0
    rgb[band & ~mask] = SELECTION_RGB


def _ring(rgb: np.ndarray, centre: tuple[float, float], radius: int) -> None:
    import cv2

    c = (int(round(centre[0])), int(round(centre[1])))
    cv2.circle(rgb, c, radius + 2, (0, 0, 0), 2, lineType=cv2.LINE_AA)
    cv2.circle(rgb, c, radius, LASER_RGB, 2, lineType=cv2.LINE_AA)


def png(rgb: np.ndarray) -> bytes:
    """PNG bytes of an RGB picture (fast compression: the page fetches several a second)."""
    import cv2

    ok, data = cv2.imencode(".png", np.ascontiguousarray(rgb[..., ::-1]),
                            [cv2.IMWRITE_PNG_COMPRESSION, 1])
    if not ok:   # pragma: no cover - cv2 encodes any uint8 image
        raise RuntimeError("PNG encoding failed")
    return data.tobytes()


__all__ = ["FRAME_EVERY_S", "FILM_SHARE", "WorldThread", "SimTable", "png"]
