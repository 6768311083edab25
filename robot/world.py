"""Build the MuJoCo world: the table, the Kinova Jaco 2 with its 3-finger hand, the objects.

Composition with :class:`mujoco.MjSpec` (SPEC §10):

* the arm (``jaco_arm.xml`` from dm-control) is attached to a base frame bolted to the
  table's near edge, at table height, with the prefix ``jaco_``;
* the hand (``jaco_hand.xml``) is attached to the arm's ``wristsite`` with
  ``site.attach_body`` and the prefix ``hand_`` (names ``jaco_hand_*``);
* every robot body gets gravity compensation, every robot joint a position actuator with a
  force limit (the controller in :mod:`robot.control` commands those set-points);
* each object comes from its own MJCF file in ``robot/assets/objects/`` (the name of the
  file is the name of the object) and is placed at a seeded random placement
  (:mod:`robot.placement`). Geoms are named ``<object>/<part>[k]``; the file's ``parts`` text says which
  names are functional parts, other geoms of the object (legs, a base plate) are structure.

Nothing here knows any object by name: which objects exist, their parts and where they
stand (``table``, ``floor`` or ``fixed``) all come from the files.
"""
from __future__ import annotations

import contextlib
import functools
import math
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import mujoco
import numpy as np

from robot.errors import RobotError
from robot import assets
from robot.placement import sample_placements

TIMESTEP = 0.002          # s; 2 ms with implicitfast is stiff enough for finger contacts
TABLE_TOP_Z = 0.72        # m; must match table.xml
TABLE_TOP_GEOM = "table/supportingPart"   # the work table's top geom (table.xml)
BASE_POS = (0.0, 0.0, TABLE_TOP_Z)   # the arm's base frame, on the table's near edge

# Names of the robot's elements after composition (the arm's file names, prefixed).
ARM_PREFIX = "jaco_"
ARM_JOINTS = tuple(f"{ARM_PREFIX}joint_{i}" for i in range(1, 7))
FINGER_JOINTS = tuple(f"{ARM_PREFIX}hand_finger_{i}" for i in range(1, 4))
FINGER_BODIES = tuple((f"{ARM_PREFIX}hand_b_finger_{i}", f"{ARM_PREFIX}hand_b_finger_tip_{i}")
                      for i in range(1, 4))
GRIP_SITE = f"{ARM_PREFIX}hand_gripsite"
PINCH_SITE = f"{ARM_PREFIX}hand_pinchsite"
HAND_BODY = f"{ARM_PREFIX}hand_hand"
# Tool centre point: on the hand's axis at the fingertips' reach (hand frame z = −0.175 m,
# between the open tips at −0.17 and the half-closed tips at −0.20), oriented like the hand.
TCP_SITE = f"{ARM_PREFIX}hand_tcp"
TCP_OFFSET = (0.0, 0.0, -0.175)
FINGER_OPEN, FINGER_CLOSED = 0.15, 1.35     # the hand file's finger joint range (rad)
# The hand's reach about the TCP, measured on the hand file's geoms:
FINGER_REACH_BELOW = 0.027  # m the half-closed fingertips reach below the TCP
PALM_ABOVE_TCP = 0.022     # m from the TCP up to the open knuckles' underside (keep above rims)
KNUCKLE_GAP = 0.044        # m between the open knuckles' inner faces
HAND_OPENING = 0.095       # m: widest part the open fingertips go around (10.8 cm less margin)

# Joint set-point gains and force limits. The Jaco 2's large joints give ~30 N·m, the small
# ones ~7 N·m (Kinova spec sheet, rounded down); fingers 2 N·m at the knuckle
# (about 20 N at the tip, below the real hand's ~25 N).
ARM_KP = (400.0, 400.0, 400.0, 150.0, 150.0, 150.0)
ARM_FORCE = (30.0, 30.0, 30.0, 7.0, 7.0, 7.0)
ARM_DAMPING = (80.0, 80.0, 80.0, 35.0, 35.0, 35.0)   # ~critical: kv = 2·sqrt(kp·armature)
FINGER_KP = 5.0
FINGER_FORCE = 2.0
# Home: elbow up, hand pointing down at TCP (0.18, 0.18, 1.0) m, off to the side away from
# the user so that the user's view of the table stays clear (solved once with robot.control).
HOME_QPOS = (2.678, 3.179, 0.989, 3.443, -1.113, 2.980)

# Contact model for objects, fingers and the table: elliptic cones with torsional friction
# (condim 4) so a three-finger friction grasp holds without any weld.
# Sliding friction 0.5 (wood, ceramic, plastic on a wooden table): high enough that nothing
# creeps, low enough that a tall cup pushed at mid-height slides rather than tips
# (it tips when μ·h > r). Finger contacts take the fingers' higher coefficient (MuJoCo
# uses the larger of the two geoms' values).
OBJECT_FRICTION = (0.5, 0.02, 0.0001)
# Fingers add rolling friction (condim 6): a part held at one end (a hammer by its head)
# pivots about the axis through the contacts unless the contacts resist rolling.
FINGER_FRICTION = (1.5, 0.02, 0.002)
# MuJoCo's contacts are soft: under a steady moment a friction grip creeps (the held object
# turns in the hand by degrees per second) even where Coulomb friction would hold it still.
# The noslip post-solver (MJCF option ``noslip_iterations``) removes that creep at about
# twice the cost of a step, so it runs only where the creep decides the task
# (:meth:`World.firm_grip`): a container held tipped past horizontal, which otherwise
# slips out of the hand or turns its lip off the target (docs/robot.md, pourWith).
FIRM_GRIP_NOSLIP_ITERATIONS = 2

_GEOM_NAME = re.compile(r"^(?P<object>[^/]+)/(?P<name>[A-Za-z_]+?)(?P<k>\d*)$")


@dataclass(frozen=True)
class ObjectAsset:
    """One object's MJCF file and what it declares about itself."""
    name: str
    path: Path
    parts: tuple[str, ...]
    placement: str           # "table", "floor" or "fixed"

    @classmethod
    def load(cls, name: str, path: Path) -> "ObjectAsset":
        spec = mujoco.MjSpec.from_file(str(path))
        texts = {t.name: t.data for t in spec.texts}
        if spec.body(name) is None:
            raise RobotError(f"{path}: no body named '{name}' (the file's name is the object's)")
        parts = tuple(texts.get("parts", "").split())
        placement = texts.get("placement", "table")
        if placement not in ("table", "floor", "fixed"):
            raise RobotError(f"{path}: placement '{placement}' is not table, floor or fixed")
        for geom in spec.geoms:
            match = _GEOM_NAME.match(geom.name or "")
            if not match or match["object"] != name:
                raise RobotError(f"{path}: geom '{geom.name}' is not named '{name}/<part>[k]'")
        return cls(name, path, parts, placement)


def available_objects() -> dict[str, ObjectAsset]:
    """Every object that has an MJCF file, by name."""
    return {name: _load_asset(name, path, path.stat().st_mtime_ns)
            for name, path in assets.object_files().items()}


def work_table(catalogue: dict[str, ObjectAsset] | None = None) -> ObjectAsset:
    """The one asset with placement ``fixed``: the work table every world is built on."""
    catalogue = available_objects() if catalogue is None else catalogue
    fixed = [a for a in catalogue.values() if a.placement == "fixed"]
    if len(fixed) != 1:
        raise RobotError(f"{assets.OBJECTS_DIR}: expected exactly one fixed asset (the work "
                         f"table), found {len(fixed)}")
    return fixed[0]


@functools.lru_cache(maxsize=None)
def _load_asset(name: str, path: Path, mtime_ns: int) -> ObjectAsset:
    # Cached per file version: perception builds thousands of worlds.
    return ObjectAsset.load(name, path)


@dataclass
class World:
    """A compiled world and the maps from MuJoCo ids back to objects and parts."""
    model: mujoco.MjModel
    data: mujoco.MjData
    objects: tuple[str, ...]
    parts: dict[str, tuple[str, ...]]
    seed: int
    arm: bool
    _labels: dict[int, tuple[str, str | None]] = field(repr=False)
    _initial_qpos: np.ndarray = field(repr=False)
    _bodies: tuple = field(repr=False, default=())
    _kinematic: mujoco.MjModel | None = field(repr=False, default=None)

    # --- labels -------------------------------------------------------------------------
    def geom_label(self, geom_id: int) -> tuple[str, str | None] | None:
        """``(object, part)`` for an object's geom (part None for structure), else None."""
        return self._labels.get(int(geom_id))

    def part_geoms(self, obj: str, part: str | None = None) -> tuple[int, ...]:
        """Geom ids of ``obj`` (all of them, or those of one functional part)."""
        if obj not in self.parts:
            raise RobotError(f"object '{obj}' is not in this world (have {', '.join(self.objects)})")
        if part is not None and part not in self.parts[obj]:
            raise RobotError(f"object '{obj}' has no part '{part}' "
                             f"(has {', '.join(self.parts[obj]) or 'none'})")
        return tuple(g for g, (o, p) in self._labels.items()
                     if o == obj and (part is None or p == part))

    def object_body(self, obj: str) -> int:
        """Body id of the object's root body."""
        body = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, obj)
        if body < 0:
            raise RobotError(f"object '{obj}' is not in this world (have {', '.join(self.objects)})")
        return body

    def object_geoms(self, obj: str) -> tuple[int, ...]:
        """The object's labelled geoms, or (an object built but not listed, such as the
        work table) the geoms of its root body."""
        if obj in self.parts:
            return self.part_geoms(obj)
        body = self.object_body(obj)
        return tuple(g for g in range(self.model.ngeom) if self.model.geom_bodyid[g] == body)

    def body_geoms(self, obj: str) -> tuple[int, ...]:
        """Every geom of the object's body tree (buttons on their slide joints included)."""
        root = self.object_body(obj)
        bodies = {b for b in range(self.model.nbody) if _under(self.model, b, root)}
        return tuple(g for g in range(self.model.ngeom) if self.model.geom_bodyid[g] in bodies)

    def object_pose(self, obj: str) -> tuple[np.ndarray, np.ndarray]:
        """(position, 3×3 rotation) of the object's root body now."""
        body = self.object_body(obj)
        return self.data.xpos[body].copy(), self.data.xmat[body].reshape(3, 3).copy()

    def centre_of_mass(self, obj: str) -> np.ndarray:
        """The centre of mass of the object's body tree now (buttons included): what a lift
        raises, wherever the object's frame sits (a hammer's frame is mid-footprint, 5.5 cm
        from the head it may be held by)."""
        return self.data.subtree_com[self.object_body(obj)].copy()

    @property
    def table_geom(self) -> int:
        """The work table's top: the default place and the support under everything."""
        return int(self.model.geom(TABLE_TOP_GEOM).id)

    @property
    def table_body(self) -> int:
        return int(self.model.geom_bodyid[self.table_geom])

    def describe(self, geoms) -> str:
        """``part(object)`` for labelled geoms, the geom's own name for anything else."""
        names = set()
        for g in geoms:
            label = self.geom_label(g)
            if label is None:
                names.add(self.model.geom(g).name or f"geom {g}")
            else:
                names.add(f"{label[1]}({label[0]})" if label[1] else label[0])
        return ", ".join(sorted(names)) or "nothing"

    @property
    def camera_names(self) -> tuple[str, ...]:
        return tuple(self.model.camera(i).name for i in range(self.model.ncam))

    @property
    def table_top_z(self) -> float:
        return TABLE_TOP_Z

    def kinematic_model(self) -> mujoco.MjModel:
        """The arm and hand among the objects as still obstacles: the model the inverse
        kinematics (:mod:`robot.ik`) plans on.

        The same composition as the world, but every object's joints removed and its root
        body made a mocap body (the planner moves it to where the live object is), no liquid,
        lights or cameras: its only degrees of freedom are the arm's and the fingers'.
        Built on first use and kept.
        """
        if self._kinematic is None:
            spec = mujoco.MjSpec.from_string(_objects_xml(self._bodies, kinematic=True))
            spec.modelname = "jaco_planning"
            _set_physics(spec)
            _attach_jaco(spec)
            self._kinematic = spec.compile()
        return self._kinematic

    @contextlib.contextmanager
    def firm_grip(self):
        """Inside: the noslip post-solver runs after every step (FIRM_GRIP_NOSLIP_ITERATIONS),
        so a friction grip holds without creeping; the model's own setting after."""
        opt = self.model.opt
        before = opt.noslip_iterations
        opt.noslip_iterations = max(before, FIRM_GRIP_NOSLIP_ITERATIONS)
        try:
            yield
        finally:
            opt.noslip_iterations = before

    def reset(self) -> None:
        """Back to the built state: home pose, objects at their sampled placements."""
        mujoco.mj_resetData(self.model, self.data)
        self.data.qpos[:] = self._initial_qpos
        if self.model.nkey:
            self.data.ctrl[:] = self.model.key_ctrl[0]
        mujoco.mj_forward(self.model, self.data)


def build_world(objects=(), seed: int = 0, arm: bool = True, shadows: bool = False,
                placements: dict[str, tuple[float, float, float]] | None = None,
                extend: Callable[[mujoco.MjSpec], None] | None = None) -> World:
    """The table, optionally the Jaco, and ``objects`` at seeded random placements.

    ``placements`` pins chosen objects to ``(x, y, yaw)`` instead of sampling them (for
    tests and for the evaluation's reachability sweeps). ``table`` may be listed like any
    object: the work table is always built, but its geoms carry the ``table`` label only
    when it is one of ``objects``. ``extend(spec)``, if given, runs on the composed spec
    before it compiles (e.g. :mod:`robot.liquid` adds its drops there).
    """
    objects = tuple(objects)
    catalogue = available_objects()
    unknown = [o for o in objects if o not in catalogue]
    if unknown:
        raise RobotError(f"no MJCF asset for object(s) {', '.join(unknown)} "
                         f"(have {', '.join(sorted(catalogue))})")
    if len(set(objects)) != len(objects):
        raise RobotError(f"objects listed twice: {', '.join(objects)}")
    table = work_table(catalogue)
    rng = np.random.default_rng(seed)

    movable = [catalogue[o] for o in objects if catalogue[o].placement != "fixed"]
    poses = sample_placements(movable, rng, placements or {}, TABLE_TOP_Z)
    bodies = [(table, (0.0, 0.0, 0.0), 0.0)]
    bodies += [(a, poses[a.name][:3], poses[a.name][3]) for a in movable]
    spec = mujoco.MjSpec.from_string(_objects_xml(bodies))
    spec.modelname = "jaco_table_world"
    _set_physics(spec)
    _add_scenery(spec, shadows)
    if arm:
        _attach_jaco(spec)
    _add_cameras(spec)
    if extend is not None:
        extend(spec)

    model = spec.compile()
    # The home keyframe needs the full qpos vector, known only once compiled: the arm at
    # HOME_QPOS, the objects where they were placed. Add it and compile again (cheap).
    qpos0 = model.qpos0.copy()
    ctrl0 = np.zeros(model.nu)
    if arm:
        for adr, q in zip(_arm_qpos_addresses(model), HOME_QPOS):
            qpos0[adr] = q
        ctrl0 = _home_ctrl(model)
        spec.add_key(name="home", qpos=qpos0.tolist(), ctrl=ctrl0.tolist())
        model = spec.compile()
    _tune_contacts(model, [table.name] + [a.name for a in movable])
    data = mujoco.MjData(model)
    data.qpos[:] = qpos0
    data.ctrl[:] = ctrl0
    mujoco.mj_forward(model, data)

    labels = _labels(model, {a.name: a for a in [table] + movable}, set(objects))
    parts = {o: catalogue[o].parts for o in objects}
    world = World(model, data, objects, parts, seed, arm, labels, qpos0, tuple(bodies))
    return world


# --- composition ---------------------------------------------------------------------------

def _set_physics(spec: mujoco.MjSpec) -> None:
    spec.option.timestep = TIMESTEP
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = 10.0        # stiffer friction: fewer slips in a finger grasp
    spec.visual.global_.offwidth = 1280
    spec.visual.global_.offheight = 960
    spec.visual.quality.shadowsize = 2048


def _add_scenery(spec: mujoco.MjSpec, shadows: bool) -> None:
    # Floor friction 0.2 (chair glides on smooth tiles): a chair pushed at its seat slides
    # rather than tips (it tips when μ·h exceeds half its leg base: 0.2·0.5 < 0.11 m).
    spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE,
                            size=[3, 3, 0.05], rgba=[0.55, 0.6, 0.65, 1],
                            friction=[0.2, 0.005, 0.0001], priority=1)   # its own friction wins
    for pos, direction in (((0.3, -0.6, 2.2), (0.0, 0.3, -1.0)),
                           ((0.8, 0.8, 2.0), (-0.3, -0.3, -1.0))):
        spec.worldbody.add_light(pos=list(pos), dir=list(direction), castshadow=shadows,
                                 diffuse=[0.6, 0.6, 0.6], specular=[0.1, 0.1, 0.1])


def _add_cameras(spec: mujoco.MjSpec) -> None:
    """``user_view``: eyes of a seated wheelchair user beside the arm's base, looking at the
    table; ``overhead``: straight down on the table; ``front``: across the table at the arm.

    The user looks a little to the left of the table's centre and down (at a point 10 cm below
    the top, 14 cm towards +y): the chair beside the table's +y edge is then in view, its aim
    point some 17 px inside the 240×192 frame, while the far right corner of the table region
    stays 10 px inside it (an aim point a few px from the border cannot be pointed at).
    """
    cams = {
        "user_view": ((-0.30, -0.45, 1.22), (0.38, 0.14, TABLE_TOP_Z - 0.10)),
        "overhead": ((0.40, 0.0, 1.75), (0.40, 0.0, TABLE_TOP_Z)),
        "front": ((1.35, 0.0, 1.25), (0.35, 0.0, TABLE_TOP_Z)),
        "side": ((0.40, -1.30, 1.20), (0.40, -0.2, 0.6)),
    }
    for name, (eye, target) in cams.items():
        spec.worldbody.add_camera(name=name, pos=list(eye), quat=_look_at(eye, target), fovy=55)


def _look_at(eye, target) -> list[float]:
    """Quaternion of a camera at ``eye`` looking at ``target`` with world z up.

    A MuJoCo camera looks along its −z axis with +y up, so its rotation matrix has columns
    (x, y, z) = (right, up, −forward).
    """
    forward = np.asarray(target, float) - np.asarray(eye, float)
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    if np.linalg.norm(right) < 1e-6:          # looking straight down: pick x as right
        right = np.array([0.0, -1.0, 0.0]) if forward[2] < 0 else np.array([0.0, 1.0, 0.0])
        right = np.cross(right, forward)
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    mat = np.column_stack([right, up, -forward])
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, mat.flatten())
    return quat.tolist()


def _objects_xml(bodies, kinematic: bool = False) -> str:
    """One MJCF document holding every object's body at its pose (``kinematic``: without
    joints, each root a mocap body, see :meth:`World.kinematic_model`).

    The objects' bodies are merged as XML rather than with ``attach_body``: attaching keeps
    names only with an empty prefix, which MuJoCo warns about on stdout (and ``--json``
    output must stay clean); the object files hold nothing but a body tree, so a merge is
    exact.
    """
    root = ET.Element("mujoco", model="jaco_table_world")
    world = ET.SubElement(root, "worldbody")
    for asset, pos, yaw in bodies:
        body = ET.parse(asset.path).getroot().find(f"worldbody/body[@name='{asset.name}']")
        # The sampled yaw turns the file's own orientation (a chair faces the table).
        designed = np.array([float(v) for v in body.get("quat", "1 0 0 0").split()])
        turned = np.zeros(4)
        mujoco.mju_mulQuat(turned, np.array([math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)]),
                           designed)
        body.set("pos", " ".join(f"{v:.6f}" for v in pos))
        body.set("quat", " ".join(f"{v:.8f}" for v in turned))
        if kinematic:
            for parent in body.iter():
                for joint in [c for c in parent if c.tag in ("joint", "freejoint")]:
                    parent.remove(joint)
            if asset.placement != "fixed":
                body.set("mocap", "true")
        world.append(body)
    return ET.tostring(root, encoding="unicode")


def _attach_jaco(spec: mujoco.MjSpec) -> None:
    arm = mujoco.MjSpec.from_file(str(assets.jaco_arm_xml()))
    hand = mujoco.MjSpec.from_file(str(assets.jaco_hand_xml()))
    wrist = arm.site("wristsite")
    wrist.attach_body(hand.body("hand"), "hand_", "")   # nested: names become jaco_hand_*
    base = spec.worldbody.add_frame(pos=list(BASE_POS))
    base.attach_body(arm.body("b_base"), ARM_PREFIX, "")
    # The arm's own contact excludes (base/shoulder, hand/fingers) come along with the
    # attachment under the prefixes.
    spec.body(HAND_BODY).add_site(name=TCP_SITE, pos=list(TCP_OFFSET), group=4)
    robot_bodies = [b for b in spec.bodies if b.name.startswith(ARM_PREFIX)]
    for body in robot_bodies:
        body.gravcomp = 1.0
    for i, name in enumerate(ARM_JOINTS):
        joint = spec.joint(name)
        act = spec.add_actuator(name=name, target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_position(kp=ARM_KP[i], kv=ARM_DAMPING[i])
        act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.forcerange = [-ARM_FORCE[i], ARM_FORCE[i]]
        if joint.limited == mujoco.mjtLimited.mjLIMITED_TRUE:
            act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
            act.ctrlrange = list(joint.range)
        else:
            act.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE
    for name in FINGER_JOINTS:
        act = spec.add_actuator(name=name, target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_position(kp=FINGER_KP, kv=0.1)
        act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.forcerange = [-FINGER_FORCE, FINGER_FORCE]
        act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.ctrlrange = [FINGER_OPEN, FINGER_CLOSED]
    for geom in spec.geoms:
        if geom.name.startswith(ARM_PREFIX + "hand_finger"):
            geom.condim = 6
            geom.friction = list(FINGER_FRICTION)


def _home_ctrl(model: mujoco.MjModel) -> np.ndarray:
    ctrl = np.zeros(model.nu)
    for name, q in zip(ARM_JOINTS, HOME_QPOS):
        ctrl[model.actuator(name).id] = q
    for name in FINGER_JOINTS:
        ctrl[model.actuator(name).id] = FINGER_OPEN
    return ctrl


def _arm_qpos_addresses(model: mujoco.MjModel) -> list[int]:
    return [int(model.jnt_qposadr[model.joint(name).id]) for name in ARM_JOINTS]


def _tune_contacts(model: mujoco.MjModel, object_names: list[str]) -> None:
    """Friction-grasp contact model on object geoms (see OBJECT_FRICTION)."""
    for gid in range(model.ngeom):
        name = model.geom(gid).name
        if "/" in name and name.split("/", 1)[0] in object_names:
            model.geom_condim[gid] = 4
            model.geom_friction[gid] = OBJECT_FRICTION


def _under(model, body: int, root: int) -> bool:
    """Whether ``body`` is ``root`` or hangs below it in the body tree."""
    while body > 0:
        if body == root:
            return True
        body = model.body_parentid[body]
    return False


def _labels(model, assets_by_name, requested) -> dict[int, tuple[str, str | None]]:
    labels: dict[int, tuple[str, str | None]] = {}
    for gid in range(model.ngeom):
        match = _GEOM_NAME.match(model.geom(gid).name)
        if not match or match["object"] not in assets_by_name or match["object"] not in requested:
            continue
        asset = assets_by_name[match["object"]]
        part = match["name"] if match["name"] in asset.parts else None
        labels[gid] = (asset.name, part)
    return labels
