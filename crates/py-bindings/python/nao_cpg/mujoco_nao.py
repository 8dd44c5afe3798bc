"""MuJoCo as a second physics engine for the NAO, to check Rapier's results.

The MuJoCo model is written as MJCF from the URDF (not through MuJoCo's URDF
importer, which ignores ``<mimic>`` and cannot lock a joint at a nonzero
angle), reduced as the Rapier model is: the locked joints are welded at their
lock angle, the 12 walking joints are hinges with their limits, the torso has
a free joint. The servo is the Rapier side's: a PD torque limited by the
motor's torque-speed line, the targets held for each 10 ms control period.
Sensors and walk metrics follow ``nao-sim``'s ``sensors.rs`` and
``metrics.rs``.

- :func:`build_mjcf`: the MJCF text of a URDF.
- :class:`NaoMujoco`: the model and its state, stepped one control period at
  a time, with its sensors.
- :func:`walk_mujoco`: a CPG walk in MuJoCo, with the metrics of
  ``nao_cpg.walk``.
"""

from __future__ import annotations

import ctypes
import math
import xml.etree.ElementTree as ET
from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal, Protocol, Union

import numpy as np
import numpy.typing as npt

import nao_cpg
import nao_cpg.spec
from nao_cpg.spec import WalkSpec

try:
    import mujoco  # type: ignore[import-untyped, import-not-found, unused-ignore]
except ImportError:  # reported by require_mujoco, so that the package imports without it
    mujoco = None

Contact = Literal["soft", "stiff", "rigid"]
CONTACTS: tuple[Contact, ...] = ("soft", "stiff", "rigid")
F64 = npt.NDArray[np.float64]
Push = tuple[float, Sequence[float]]
GaitArg = Union[None, str, Path, Sequence[float], "nao_cpg.CpgParams"]

#: Physics time step, s (the default of the soft and stiff contacts).
PHYSICS_DT = 0.001
#: The longest step of the rigid contacts, s: their time constant is
#: :data:`RIGID_TIMECONST_STEPS` steps, and converged figures need it at 1 ms or less.
RIGID_DT = 0.00025
#: The rigid contacts' time constant in physics steps (MuJoCo asks for at least 2).
RIGID_TIMECONST_STEPS = 4
#: How often the joint targets change, s (the NAO motion board's 100 Hz).
CONTROL_DT = 0.01
GRAVITY = 9.81
FRICTION = 1.0
FOOT_LINKS = ("l_ankle", "r_ankle")
#: The fall detector of ``metrics.rs``.
FALL_HEIGHT_FRACTION = 0.6
FALL_TILT_RAD = 0.8
#: The shortest interval without foot force that counts as a swing, s.
MIN_SWING_S = 0.1


def step_for(contact: Contact, dt: float = PHYSICS_DT) -> float:
    """The physics step ``contact`` walks at when ``dt`` is asked for, s: the rigid contacts'
    is at most :data:`RIGID_DT`."""
    return min(dt, RIGID_DT) if contact == "rigid" else dt


class MujocoMissingError(ImportError):
    """The ``mujoco`` package is not installed."""


def require_mujoco() -> Any:
    """The ``mujoco`` module, or a :class:`MujocoMissingError` saying how to get it."""
    if mujoco is None:
        raise MujocoMissingError(
            "the mujoco package is not installed: pip install 'mujoco>=4,<5'"
        )
    return mujoco


# -- the servo -------------------------------------------------------------------------------


@dataclass(frozen=True)
class ServoJoint:
    """One actuated joint's servo and motor."""

    name: str
    kp: float
    kd: float
    effort_nm: float
    stall_nm: float
    velocity_rad_s: float
    lower: float
    upper: float
    armature: float = 0.0
    #: Whether the torque-speed line limits the torque (else only the effort does).
    speed_limited: bool = True


def _float(d: Mapping[str, Any], key: str) -> float:
    return float(d[key])


def servo_model() -> list[ServoJoint]:
    """The servos of the actuated joints, as the Rapier side has them
    (``nao_cpg.servo_model()``)."""
    return [
        ServoJoint(
            name=str(d["name"]),
            kp=_float(d, "kp"),
            kd=_float(d, "kd"),
            effort_nm=_float(d, "effort_nm"),
            stall_nm=_float(d, "stall_nm"),
            velocity_rad_s=_float(d, "velocity_rad_s"),
            lower=_float(d, "lower"),
            upper=_float(d, "upper"),
            armature=_float(d, "armature"),
            speed_limited=bool(d.get("speed_limited", True)),
        )
        for d in nao_cpg.servo_model()
    ]


def locked_joints() -> dict[str, float]:
    """The joints the reduced model welds, with their angles (rad)."""
    return {str(k): float(v) for k, v in nao_cpg.locked_joints().items()}


def stand_pose() -> dict[str, float]:
    """The stand pose (rad)."""
    return {str(k): float(v) for k, v in nao_cpg.stand_pose().items()}


@dataclass(frozen=True)
class ServoArrays:
    """The servo parameters as arrays, in joint order, for the per-step torque."""

    kp: F64
    kd: F64
    effort: F64
    stall: F64
    omega: F64
    speed_limited: npt.NDArray[np.bool_]

    @staticmethod
    def of(joints: Sequence[ServoJoint]) -> ServoArrays:
        def a(values: Sequence[float]) -> F64:
            return np.asarray(values, dtype=np.float64)

        return ServoArrays(
            kp=a([j.kp for j in joints]),
            kd=a([j.kd for j in joints]),
            effort=a([j.effort_nm for j in joints]),
            stall=a([j.stall_nm for j in joints]),
            omega=a([j.velocity_rad_s for j in joints]),
            speed_limited=np.array([j.speed_limited for j in joints], dtype=np.bool_),
        )


def native_servo(s: ServoArrays) -> nao_cpg._nao_cpg.MujocoServo:
    """The servo that MuJoCo runs inside ``mj_step`` (:func:`driving`)."""
    return nao_cpg._nao_cpg.MujocoServo(s.kp, s.kd, s.effort, s.stall, s.omega, s.speed_limited)


# MuJoCo's control callback, ``void (*)(const mjModel*, mjData*)``: native, so MuJoCo calls it
# without Python in each physics step. Once installed it stays: it leaves unbound data alone,
# and so a thread's stepping never finds it gone while another's is still bound.
_CONTROL: Any = None


@contextmanager
def driving(servo: nao_cpg._nao_cpg.MujocoServo, data: Any, targets: F64, qpos: slice,
            dof: slice) -> Iterator[None]:
    """Within it, each ``mj_step`` of ``data`` first sets its joints' applied forces, the
    joints ``qpos``/``dof`` of the data's arrays: the limited servo torque towards
    ``targets`` plus ``kd qd`` (the joints' damping ``kd``, integrated implicitly by MuJoCo,
    gives back ``-kd qd``); outside it, ``mj_forward`` leaves them as the last step set them.
    Raises ``RuntimeError`` if another control callback is installed (MuJoCo has one)."""
    global _CONTROL
    mj = require_mujoco()
    if _CONTROL is None:
        signature = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_void_p)
        _CONTROL = signature(nao_cpg._nao_cpg.mujoco_servo_callback())
    installed = mj.get_mjcb_control()
    if installed is None:
        mj.set_mjcb_control(_CONTROL)
    elif installed is not _CONTROL:
        raise RuntimeError("the MuJoCo robot's servo is MuJoCo's control callback, and another"
                           " one is installed (mujoco.set_mjcb_control)")
    servo.bind(data._address, data.qpos[qpos], data.qvel[dof], data.qfrc_applied[dof],
               targets)
    try:
        yield
    finally:
        servo.unbind(data._address)


def servo_response(
    servo: ServoJoint, inertia: float, target: float, seconds: float, dt: float = PHYSICS_DT
) -> tuple[F64, F64, F64]:
    """One servo driving a free-spinning body of ``inertia`` (kg m^2) about its hinge, no
    gravity, from rest at 0 to the held ``target``: times, angles and speeds after each
    physics step of ``dt`` (s). The same joint and forces as the robot's, to check against the servo's
    closed form."""
    mj = require_mujoco()
    xml = f"""<mujoco><compiler angle="radian" autolimits="true"/>
      <option timestep="{dt}" gravity="0 0 0" integrator="implicitfast"/>
      <worldbody><body><joint name="j" type="hinge" axis="0 1 0" damping="{servo.kd}"
        armature="{servo.armature}" range="{servo.lower} {servo.upper}"/>
        <inertial pos="0 0 0" mass="1" diaginertia="{inertia} {inertia} {inertia}"/>
      </body></worldbody></mujoco>"""
    model = mj.MjModel.from_xml_string(xml)
    data = mj.MjData(model)
    n = round(seconds / dt)
    t, q, qd = np.zeros(n), np.zeros(n), np.zeros(n)
    joint = slice(0, 1)
    with driving(native_servo(ServoArrays.of([servo])), data, np.array([target]), joint, joint):
        for k in range(n):
            mj.mj_step(model, data)
            t[k], q[k], qd[k] = data.time, data.qpos[0], data.qvel[0]
    return t, q, qd


# -- the URDF --------------------------------------------------------------------------------


def rpy_matrix(rpy: Sequence[float]) -> F64:
    """URDF's fixed-axis roll-pitch-yaw: ``Rz(yaw) Ry(pitch) Rx(roll)``."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = (math.cos(r), math.sin(r), math.cos(p), math.sin(p),
                              math.cos(y), math.sin(y))
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def axis_angle_matrix(axis: F64, angle: float) -> F64:
    """Rotation by ``angle`` about the unit ``axis`` (Rodrigues)."""
    x, y, z = axis / np.linalg.norm(axis)
    k = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    out: F64 = np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)
    return out


def xyaxes(r: F64) -> str:
    """MJCF's ``xyaxes`` of a rotation matrix: its frame's x and y axes, exact where a
    quaternion would need a conversion."""
    return _fmt([*r[:, 0], *r[:, 1]])


@dataclass(frozen=True)
class Frame:
    """A rigid transform: rotation matrix and translation."""

    rot: F64
    pos: F64

    def __matmul__(self, other: Frame) -> Frame:
        return Frame(self.rot @ other.rot, self.rot @ other.pos + self.pos)


def _origin(el: ET.Element | None) -> Frame:
    if el is None:
        return Frame(np.eye(3), np.zeros(3))
    xyz = [float(v) for v in el.get("xyz", "0 0 0").split()]
    rpy = [float(v) for v in el.get("rpy", "0 0 0").split()]
    return Frame(rpy_matrix(rpy), np.array(xyz))


@dataclass(frozen=True)
class Geom:
    """A collision primitive in its link's frame: ``box`` (half sizes), ``sphere``
    (radius), ``capsule`` (radius, half length; a URDF cylinder is read as one, as
    ``nao-sim`` does)."""

    kind: Literal["box", "sphere", "capsule"]
    size: tuple[float, ...]
    frame: Frame


@dataclass(frozen=True)
class UrdfLink:
    name: str
    mass: float
    com: F64
    inertia: F64
    geoms: tuple[Geom, ...]


@dataclass(frozen=True)
class UrdfJoint:
    name: str
    kind: str
    parent: str
    child: str
    origin: Frame
    axis: F64
    lower: float
    upper: float
    effort: float
    velocity: float


@dataclass(frozen=True)
class UrdfRobot:
    links: dict[str, UrdfLink]
    joints: tuple[UrdfJoint, ...]
    root: str

    def joint(self, name: str) -> UrdfJoint:
        for j in self.joints:
            if j.name == name:
                return j
        raise KeyError(f"the URDF has no joint `{name}`")

    def children(self, link: str) -> list[UrdfJoint]:
        return [j for j in self.joints if j.parent == link]

    def total_mass(self) -> float:
        return sum(link.mass for link in self.links.values())


def _geom(el: ET.Element, link: str) -> Geom:
    frame = _origin(el.find("origin"))
    g = el.find("geometry")
    shape = g[0] if g is not None and len(g) else None
    if shape is None:
        raise ValueError(f"link `{link}`: a collision without geometry")
    if shape.tag == "box":
        half = tuple(float(v) / 2.0 for v in shape.get("size", "").split())
        return Geom("box", half, frame)
    if shape.tag == "sphere":
        return Geom("sphere", (float(shape.get("radius", "0")),), frame)
    if shape.tag in ("cylinder", "capsule"):
        radius = float(shape.get("radius", "0"))
        return Geom("capsule", (radius, float(shape.get("length", "0")) / 2.0), frame)
    raise ValueError(f"link `{link}`: collision geometry `{shape.tag}` is not a primitive")


def parse_urdf(text: str) -> UrdfRobot:
    """The links (mass properties, collision primitives) and joints of a URDF."""
    root = ET.fromstring(text)
    links: dict[str, UrdfLink] = {}
    for el in root.iter("link"):
        name = el.get("name", "")
        inertial = el.find("inertial")
        mass, com, inertia = 0.0, np.zeros(3), np.zeros((3, 3))
        if inertial is not None:
            frame = _origin(inertial.find("origin"))
            m = inertial.find("mass")
            mass = float(m.get("value", "0")) if m is not None else 0.0
            i = inertial.find("inertia")
            if i is not None:
                g = {k: float(i.get(k, "0")) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
                local = np.array(
                    [
                        [g["ixx"], g["ixy"], g["ixz"]],
                        [g["ixy"], g["iyy"], g["iyz"]],
                        [g["ixz"], g["iyz"], g["izz"]],
                    ]
                )
                # The URDF inertia is in the inertial frame: into the link frame.
                inertia = frame.rot @ local @ frame.rot.T
            com = frame.pos
        geoms = tuple(_geom(c, name) for c in el.iter("collision"))
        links[name] = UrdfLink(name, mass, com, inertia, geoms)
    joints = []
    for el in root.iter("joint"):
        parent, child = el.find("parent"), el.find("child")
        limit = el.find("limit")
        axis_el = el.find("axis")
        axis = np.array([float(v) for v in (axis_el.get("xyz", "1 0 0") if axis_el is not None
                                            else "1 0 0").split()])

        def lim(key: str, default: float) -> float:
            return float(limit.get(key, default)) if limit is not None else default

        joints.append(
            UrdfJoint(
                name=el.get("name", ""),
                kind=el.get("type", "fixed"),
                parent=parent.get("link", "") if parent is not None else "",
                child=child.get("link", "") if child is not None else "",
                origin=_origin(el.find("origin")),
                axis=axis / np.linalg.norm(axis),
                lower=lim("lower", -math.inf),
                upper=lim("upper", math.inf),
                effort=lim("effort", math.inf),
                velocity=lim("velocity", math.inf),
            )
        )
    children = {j.child for j in joints}
    roots = [n for n in links if n not in children]
    if len(roots) != 1:
        raise ValueError(f"the URDF is not a tree: root links {roots}")
    return UrdfRobot(links, tuple(joints), roots[0])


# -- the MJCF --------------------------------------------------------------------------------


def _fmt(values: Sequence[float] | F64) -> str:
    return " ".join(f"{float(v):.9g}" for v in values)


def build_mjcf(
    urdf_text: str,
    *,
    walking: Sequence[ServoJoint],
    locked: Mapping[str, float],
    contact: Contact = "soft",
    dt: float | None = None,
) -> str:
    """The MJCF text of the reduced robot on a ground plane, time step ``dt`` (s; by default
    the contact's :func:`step_for`).

    Locked joints (and fixed ones) weld their child at the lock angle; each walking joint
    is a hinge with its limits and the servo's damping (integrated implicitly, see
    :class:`NaoMujoco`); other movable joints are welded at 0. The robot's geoms collide
    only with the ground. ``contact``: ``"soft"`` is MuJoCo's default contact, ``"stiff"``
    an elliptic friction cone with ``solref="0.004 1"``, ``"rigid"`` the same cone with a time
    constant of :data:`RIGID_TIMECONST_STEPS` steps (1 ms at :data:`RIGID_DT`): the limit in
    which MuJoCo's walks stop changing with the contact's softness, and Rapier's contact model
    (a velocity-level constraint).
    """
    if contact not in CONTACTS:
        raise ValueError(f"contact must be one of {CONTACTS}, got {contact!r}")
    dt = step_for(contact) if dt is None else dt
    if contact == "rigid" and not dt <= RIGID_DT:
        raise ValueError(f"the rigid contacts need a physics step of at most {RIGID_DT} s,"
                         f" got {dt} s")
    robot = parse_urdf(urdf_text)
    servos = {s.name: s for s in walking}
    mj = ET.Element("mujoco", model="nao_reduced")
    ET.SubElement(mj, "compiler", angle="radian", inertiafromgeom="false", autolimits="true")
    opt = ET.SubElement(
        mj, "option", timestep=f"{dt}", gravity=f"0 0 {-GRAVITY}",
        integrator="implicitfast",
    )
    if contact in ("stiff", "rigid"):
        opt.set("cone", "elliptic")
    default = ET.SubElement(mj, "default")
    # Sliding friction only (Rapier has no torsional or rolling friction).
    dgeom = ET.SubElement(default, "geom", friction=f"{FRICTION} 0 0", condim="3")
    if contact == "stiff":
        dgeom.set("solref", "0.004 1")
    elif contact == "rigid":
        dgeom.set("solref", f"{RIGID_TIMECONST_STEPS * dt:.9g} 1")
    world = ET.SubElement(mj, "worldbody")
    # The ground collides with the robot (contype 1); the robot's geoms not with each other.
    ET.SubElement(world, "geom", name="ground", type="plane", size="50 50 0.1",
                  contype="0", conaffinity="1")

    def add_body(parent_el: ET.Element, link: str, frame: Frame, joint: UrdfJoint | None) -> None:
        body = ET.SubElement(parent_el, "body", name=link, pos=_fmt(frame.pos),
                             xyaxes=xyaxes(frame.rot))
        if joint is None:
            ET.SubElement(body, "freejoint", name="root")
        elif joint.name in servos:
            s = servos[joint.name]
            ET.SubElement(body, "joint", name=joint.name, type="hinge", axis=_fmt(joint.axis),
                          range=_fmt([s.lower, s.upper]), damping=f"{s.kd}",
                          armature=f"{s.armature}")
        lk = robot.links[link]
        if lk.mass > 0.0:
            i = lk.inertia
            ET.SubElement(body, "inertial", pos=_fmt(lk.com), mass=f"{lk.mass:.9g}",
                          fullinertia=_fmt([i[0, 0], i[1, 1], i[2, 2], i[0, 1], i[0, 2], i[1, 2]]))
        for k, g in enumerate(lk.geoms):
            size = g.size
            ET.SubElement(body, "geom", name=f"{link}_{k}", type=g.kind, size=_fmt(size),
                          pos=_fmt(g.frame.pos), xyaxes=xyaxes(g.frame.rot),
                          contype="1", conaffinity="0", group="1")
        for child in robot.children(link):
            motion = np.eye(3)
            if child.name not in servos and child.kind in ("revolute", "continuous"):
                motion = axis_angle_matrix(child.axis, locked.get(child.name, 0.0))
            add_body(body, child.child, child.origin @ Frame(motion, np.zeros(3)), child)

    add_body(world, robot.root, Frame(np.eye(3), np.zeros(3)), None)
    return ET.tostring(mj, encoding="unicode")


# -- the simulation --------------------------------------------------------------------------


@dataclass
class Sensors:
    """One reading: each foot's total normal force (N, left then right), trunk pitch and
    roll (rad), the gyrometer (torso angular velocity in the torso frame, rad/s), each
    sole's height above z = 0 (m), the torso frame's position (m), each foot body's frame and
    its centre of pressure in that frame (m, None for a foot without contact)."""

    foot_n: tuple[float, float]
    pitch: float
    roll: float
    gyro: tuple[float, float, float]
    sole_m: tuple[float, float]
    torso: tuple[float, float, float]
    feet: tuple[FootFrame, FootFrame] | None = None
    pressure: tuple[Point | None, Point | None] = (None, None)


Point = tuple[float, float, float]


@dataclass(frozen=True)
class FootFrame:
    """A foot body's pose: its origin (m, world) and rotation (world from body)."""

    origin: npt.NDArray[np.float64]
    rotation: npt.NDArray[np.float64]

    def to_world(self, local: Point) -> Point:
        p = self.origin + self.rotation @ np.asarray(local)
        return (float(p[0]), float(p[1]), float(p[2]))

    def to_local(self, world: npt.NDArray[np.float64]) -> Point:
        p = self.rotation.T @ (world - self.origin)
        return (float(p[0]), float(p[1]), float(p[2]))


class NaoMujoco:
    """The reduced NAO in MuJoCo, standing in the stand pose, lowest foot point at z = 0.

    The servo: MuJoCo integrates each walking joint's damping ``kd`` implicitly (the
    ``implicitfast`` integrator), as explicit damping at 1 ms is marginal on the light
    links; each physics step applies the rest of the limited servo torque,
    ``torque + kd qd``, as a generalized force (:func:`driving`).
    """

    def __init__(self, *, contact: Contact = "soft", dt: float | None = None) -> None:
        mj = require_mujoco()
        dt = step_for(contact) if dt is None else dt
        per_control = CONTROL_DT / dt if dt > 0 else 0.0
        if not (math.isfinite(per_control) and per_control >= 1
                and abs(per_control - round(per_control)) < 1e-6):
            raise ValueError(f"the physics step {dt} s does not divide the {CONTROL_DT} s "
                             "control period")
        self.dt = dt
        # The built-in NAO, whose servos and reduction the bindings describe.
        self.urdf_text = nao_cpg.nao_urdf()
        self.robot = parse_urdf(self.urdf_text)
        self.servos = servo_model()
        self.servo = ServoArrays.of(self.servos)
        self._native = native_servo(self.servo)
        self.xml = build_mjcf(self.urdf_text, walking=self.servos, locked=locked_joints(),
                              contact=contact, dt=dt)
        self.model = mj.MjModel.from_xml_string(self.xml)
        self.data = mj.MjData(self.model)
        m = self.model
        self.joint_names = [s.name for s in self.servos]
        ids = [mj.mj_name2id(m, mj.mjtObj.mjOBJ_JOINT, n) for n in self.joint_names]
        self.qpos_idx = np.array([m.jnt_qposadr[i] for i in ids])
        self.dof_idx = np.array([m.jnt_dofadr[i] for i in ids])
        # The servo writes the joints' slices of MuJoCo's arrays: the joints come in order.
        n = len(ids)
        if (list(self.qpos_idx) != list(range(self.qpos_idx[0], self.qpos_idx[0] + n))
                or list(self.dof_idx) != list(range(self.dof_idx[0], self.dof_idx[0] + n))):
            raise ValueError("the walking joints' MuJoCo coordinates are not consecutive")
        self._qpos = slice(int(self.qpos_idx[0]), int(self.qpos_idx[0]) + n)
        self._dof = slice(int(self.dof_idx[0]), int(self.dof_idx[0]) + n)
        self.torso_id = mj.mj_name2id(m, mj.mjtObj.mjOBJ_BODY, self.robot.root)
        foot_bodies = [mj.mj_name2id(m, mj.mjtObj.mjOBJ_BODY, n) for n in FOOT_LINKS]
        self.foot_bodies = foot_bodies
        self.foot_geoms = [
            [g for g in range(m.ngeom) if m.geom_bodyid[g] == b] for b in foot_bodies
        ]
        self._geom_foot = {g: side for side in (0, 1) for g in self.foot_geoms[side]}
        self.substeps = round(per_control)
        self.targets = np.zeros(len(self.joint_names))
        self.steps = 0
        self.reset()

    def total_mass(self) -> float:
        return float(np.sum(self.model.body_mass))

    def time(self) -> float:
        return self.steps * self.dt

    def reset(self) -> None:
        """The stand pose, at rest, the lowest foot point on the ground, targets = pose."""
        mj = require_mujoco()
        d = self.data
        mj.mj_resetData(self.model, d)
        pose = stand_pose()
        q = np.array([
            min(max(pose.get(s.name, 0.0), s.lower), s.upper) for s in self.servos
        ])
        d.qpos[self.qpos_idx] = q
        d.qpos[0:3] = 0.0
        d.qpos[3:7] = (1.0, 0.0, 0.0, 0.0)
        mj.mj_kinematics(self.model, d)
        lowest = min(self.sole_heights())
        d.qpos[2] = -lowest
        self.targets = q.copy()
        self.steps = 0
        mj.mj_forward(self.model, d)

    def sole_heights(self) -> tuple[float, float]:
        """Each foot's lowest geom point above z = 0, m (from the current kinematics)."""
        m, d = self.model, self.data
        out = []
        for geoms in self.foot_geoms:
            low = math.inf
            for g in geoms:
                z = float(d.geom_xpos[g][2])
                r = d.geom_xmat[g].reshape(3, 3)
                size = m.geom_size[g]
                kind = m.geom_type[g]
                if kind == mujoco.mjtGeom.mjGEOM_BOX:
                    z -= float(np.abs(r[2]) @ size)
                elif kind == mujoco.mjtGeom.mjGEOM_CAPSULE:
                    z -= abs(float(r[2, 2])) * float(size[1]) + float(size[0])
                else:
                    z -= float(size[0])
                low = min(low, z)
            out.append(low)
        return out[0], out[1]

    def set_targets(self, targets: npt.ArrayLike) -> None:
        """The servo targets (rad, in :attr:`joint_names` order), clamped into the limits; a
        NaN keeps a joint's previous target."""
        t = np.asarray(targets, dtype=np.float64)
        lower = np.array([s.lower for s in self.servos])
        upper = np.array([s.upper for s in self.servos])
        self.targets = np.where(np.isfinite(t), np.clip(t, lower, upper), self.targets)

    def step(self, push_n_s: Sequence[float] | None = None) -> None:
        """One physics step; ``push_n_s`` an impulse on the torso's centre of mass (N s,
        world frame) delivered within it."""
        with driving(self._native, self.data, self.targets, self._qpos, self._dof):
            self._steps(1, push_n_s)

    def _steps(self, n: int, push_n_s: Sequence[float] | None) -> None:
        """``n`` physics steps in one call (inside :func:`driving`); a push in the first."""
        mj = mujoco
        d = self.data
        if push_n_s is not None:
            d.xfrc_applied[self.torso_id, 0:3] = np.asarray(push_n_s, dtype=np.float64) / self.dt
            mj.mj_step(self.model, d)
            d.xfrc_applied[self.torso_id, 0:3] = 0.0
            self.steps += 1
            n -= 1
        if n > 0:
            mj.mj_step(self.model, d, n)
            self.steps += n

    def sensors(self) -> Sensors:
        """The sensors of the current state: forward dynamics is run first, as ``mj_step``
        leaves the poses and contacts of the step's start."""
        mj = mujoco
        m, d = self.model, self.data
        mj.mj_forward(m, d)
        force = [0.0, 0.0]
        moment = [np.zeros(3), np.zeros(3)]
        f6 = np.zeros(6)
        for i in range(d.ncon):
            c = d.contact[i]
            side = self._geom_foot.get(int(c.geom1), self._geom_foot.get(int(c.geom2)))
            if side is None:
                continue
            mj.mj_contactForce(m, d, i, f6)
            if f6[0] > 0.0:
                force[side] += float(f6[0])
                moment[side] += float(f6[0]) * np.asarray(c.pos)
        frames = tuple(
            FootFrame(d.xpos[b].copy(), d.xmat[b].reshape(3, 3).copy()) for b in self.foot_bodies
        )
        feet = (frames[0], frames[1])
        pressure = tuple(
            feet[k].to_local(moment[k] / force[k]) if force[k] > 0.0 else None for k in (0, 1)
        )
        r = d.xmat[self.torso_id].reshape(3, 3)
        # z-y-x Euler angles: R = Rz(yaw) Ry(pitch) Rx(roll).
        pitch = math.asin(max(-1.0, min(1.0, -float(r[2, 0]))))
        roll = math.atan2(float(r[2, 1]), float(r[2, 2]))
        # A free joint's angular velocity is in the body frame already.
        w = d.qvel[3:6]
        p = d.xpos[self.torso_id]
        return Sensors(
            foot_n=(force[0], force[1]),
            pitch=pitch,
            roll=roll,
            gyro=(float(w[0]), float(w[1]), float(w[2])),
            sole_m=self.sole_heights(),
            torso=(float(p[0]), float(p[1]), float(p[2])),
            feet=feet,
            pressure=(pressure[0], pressure[1]),
        )

    def step_control(self, pushes: Sequence[Push] = ()) -> Sensors:
        """One control period with the targets held; the pushes whose time falls within a
        physics step are delivered in it. Returns the sensors at its end."""
        # The steps that deliver a push; the stretches between them run in one mj_step call.
        blows: list[tuple[int, list[float]]] = []
        for k in range(self.substeps if pushes else 0):
            start, end = (self.steps + k) * self.dt, (self.steps + k + 1) * self.dt
            due = [j for at, j in pushes if start <= at < end]
            if due:
                total = np.zeros(3)
                for j in due:
                    total += np.asarray(j, dtype=np.float64)
                if np.any(total):
                    blows.append((k, list(total)))
        with driving(self._native, self.data, self.targets, self._qpos, self._dof):
            done = 0
            for k, blow in blows:
                self._steps(k - done, None)
                self._steps(1, blow)
                done = k + 1
            self._steps(self.substeps - done, None)
        return self.sensors()


# -- metrics ---------------------------------------------------------------------------------


@dataclass
class WalkRecorder:
    """``metrics.rs``'s ``WalkRecorder``, fed once per control period."""

    path: list[tuple[float, float, float, float]] = field(default_factory=list)
    start_height: float | None = None
    fall_time: float | None = None
    #: Per foot, the swing in progress: when it started, its peak height, its start x (m).
    swing: list[tuple[float, float, float] | None] = field(default_factory=lambda: [None, None])
    clearance_sum: float = 0.0
    swings: int = 0
    advance_sum: float = 0.0
    pressed: list[tuple[Point, Point] | None] = field(default_factory=lambda: [None, None])
    slip_sum: float = 0.0

    def record(self, t: float, s: Sensors) -> bool:
        """Records a sample; returns whether the robot has fallen."""
        if self.fall_time is not None:
            return True
        x, y, z = s.torso
        self.path.append((t, x, y, z))
        start = self.start_height if self.start_height is not None else z
        self.start_height = start
        fallen = (
            not math.isfinite(z)
            or z < FALL_HEIGHT_FRACTION * start
            or not math.isfinite(s.pitch)
            or abs(s.pitch) > FALL_TILT_RAD
            or not math.isfinite(s.roll)
            or abs(s.roll) > FALL_TILT_RAD
        )
        if fallen:
            self.fall_time = t
            return True
        for side in (0, 1):
            height, loaded = s.sole_m[side], s.foot_n[side] > 0.0
            frame = s.feet[side] if s.feet else None
            foot_x = float(frame.origin[0]) if frame is not None else 0.0
            swing = self.swing[side]
            if swing is None and not loaded:
                self.swing[side] = (t, height, foot_x)
            elif swing is not None and not loaded:
                self.swing[side] = (swing[0], max(swing[1], height), swing[2])
            elif swing is not None and loaded:
                if t - swing[0] >= MIN_SWING_S and math.isfinite(swing[1]):
                    self.clearance_sum += swing[1]
                    self.swings += 1
                    self.advance_sum += foot_x - swing[2]
                self.swing[side] = None
            # Forward slip: the point pressed at the last sample, followed with the foot.
            centre, was = s.pressure[side], self.pressed[side]
            if frame is None or centre is None:
                self.pressed[side] = None
                continue
            if was is not None:
                self.slip_sum += frame.to_world(was[1])[0] - was[0][0]
            self.pressed[side] = (frame.to_world(centre), centre)
        return False

    def metrics(self) -> dict[str, Any]:
        first = self.path[0] if self.path else (0.0, 0.0, 0.0, 0.0)
        last = self.path[-1] if self.path else (0.0, 0.0, 0.0, 0.0)
        duration = last[0] - first[0]
        distance = last[1] - first[1]
        return {
            "distance_m": distance,
            "velocity_mps": distance / duration if duration > 0 else 0.0,
            "lateral_deviation_m": abs(last[2] - first[2]),
            "duration_s": duration,
            "fell": self.fall_time is not None,
            "fall_time_s": self.fall_time,
            "swings": self.swings,
            "swing_clearance_m": self.clearance_sum / self.swings if self.swings else 0.0,
            "forward_slip_m": self.slip_sum / 2.0,
            "swing_advance_m": self.advance_sum / 2.0,
        }


# -- the controller --------------------------------------------------------------------------


class Controller(Protocol):
    """What drives the walk: ``nao_cpg.Pilot``, or anything stepped the same way."""

    @property
    def joint_names(self) -> list[str]: ...

    def step(
        self, left_foot_n: float, right_foot_n: float, trunk_pitch_rad: float,
        trunk_pitch_rate_rad_s: float,
    ) -> npt.NDArray[np.float32]: ...


def load_gait_arg(gait: GaitArg) -> Any:
    """``gait`` as ``nao_cpg.walk`` takes it: a path stays a path (a gait file replays its
    own walk), the rest become its genes."""
    if isinstance(gait, (str, Path)):
        return gait
    return load_genes(gait)


def mujoco_pushes(spec: WalkSpec) -> list[Push]:
    """The spec's pushes as MuJoCo's blows, once it is checked that the MuJoCo robot can walk
    the spec: flat ground, a control period of ``CONTROL_DT``, blows only (no steady push).
    A ``ValueError`` names what it cannot walk."""
    if not isinstance(spec.ground, nao_cpg.spec.Flat):
        raise ValueError("the MuJoCo robot walks on flat ground only, not on"
                         f" {type(spec.ground).__name__}")
    if spec.physics.control_period_s != CONTROL_DT:
        raise ValueError(f"the MuJoCo robot's control period is {CONTROL_DT} s, the spec's"
                         f" {spec.physics.control_period_s} s")
    out: list[Push] = []
    for p in spec.pushes:
        if p.duration_s != 0.0:
            raise ValueError(f"the MuJoCo robot takes blows only, not a {p.duration_s} s push")
        out.append((p.at_s, tuple(p.impulse_n_s)))
    return out


def load_genes(gait: GaitArg) -> list[float] | None:
    """The 11 genes of a gait: ``None`` (Table 4), a gait JSON file (its ``params``), 11
    numbers or a ``CpgParams``, read as ``nao_cpg.walk`` reads them. Raises ``ValueError``/
    ``OSError`` naming the problem."""
    return None if gait is None else nao_cpg.gait_genes(gait)


def walk_mujoco(
    gait: GaitArg = None,
    *,
    spec: WalkSpec | None = None,
    pushes: Sequence[Push] = (),
    contact: Contact = "soft",
    dt: float | None = None,
    sim: NaoMujoco | None = None,
    trace: list[Sensors] | None = None,
) -> dict[str, Any]:
    """Walks the gait in MuJoCo as ``spec`` says (by default the walk the gait replays,
    :func:`nao_cpg.spec.replay`): its duration and its controller (feedback, warm-up, ramp),
    stopping at a fall, with ``pushes`` (blows on the torso) on top of the spec's own. Returns
    the metrics of ``nao_cpg.walk``: ``distance_m``, ``lateral_deviation_m``, ``fell``,
    ``fall_time_s``, ``swings``, ``swing_clearance_m``, ``velocity_mps``, ``duration_s``,
    ``phase_resets``.

    The spec's ground must be flat and its control period MuJoCo's ``CONTROL_DT``; its
    physics settings are Rapier's and do not apply here. ``dt`` is MuJoCo's physics step (s;
    by default the contact's :func:`step_for`). ``sim`` reuses a :class:`NaoMujoco` (reset
    first; its contact and step then apply);
    ``trace`` collects the sensors read after each control period (the first: the initial
    standing state). Raises ``ValueError`` naming what MuJoCo cannot walk.
    """
    if spec is None:
        spec = nao_cpg.spec.replay(load_gait_arg(gait))
    pushes = [*pushes, *mujoco_pushes(spec)]
    seconds = spec.seconds
    if not (math.isfinite(seconds) and seconds > 0):
        raise ValueError(f"seconds must be positive, got {seconds}")
    genes = load_genes(gait)
    nao = sim if sim is not None else NaoMujoco(contact=contact, dt=dt)
    nao.reset()
    s = nao.sensors()
    controller: Controller = nao_cpg.Pilot(genes, spec=spec)
    # The controller may also name the locked joints: their targets have no joint here.
    driven = [(k, nao.joint_names.index(n)) for k, n in enumerate(controller.joint_names)
              if n in nao.joint_names]
    if len(driven) != len(nao.joint_names):
        raise ValueError(f"the controller drives {controller.joint_names}, "
                         f"not all of {nao.joint_names}")
    source = [k for k, _ in driven]
    order = [i for _, i in driven]
    recorder = WalkRecorder()
    recorder.record(nao.time(), s)
    if trace is not None:
        trace.append(s)
    targets = np.array(nao.targets)
    for _ in range(round(seconds / CONTROL_DT)):
        out = controller.step(s.foot_n[0], s.foot_n[1], s.pitch, s.gyro[1])
        targets[order] = out[source]
        nao.set_targets(targets)
        s = nao.step_control(pushes)
        if trace is not None:
            trace.append(s)
        if recorder.record(nao.time(), s):
            break
    metrics = recorder.metrics()
    metrics["phase_resets"] = int(getattr(controller, "phase_resets", 0))
    return metrics
