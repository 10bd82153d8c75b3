"""The MJCF of the 3D scene: a table, toy blocks, the NAO V5 standing behind it, a fixed camera.

Frames: MuJoCo works in metres, world X along the table row (the protocols' x), Z up (their y),
Y away from the camera (depth). The table top is Z = 0; every block stands with its centre in
the plane Y = 0 (the protocols' plane), its front face :data:`BLOCK_FRONT_MM` before it. The table
runs from x = -300 to +300 mm, :data:`TABLE_THICKNESS_MM` thick, its front face 5 mm in front of
the blocks' front faces, with the ruler's dark marks (:class:`~petri_imitation.world.camera.RulerMarks`)
on it as thin boxes, so the camera's perceiver can calibrate from it. A wall stands behind.

The NAO faces the camera from behind the table: its torso origin stands ``depth_mm`` (140 mm)
behind the blocks' plane and ``-table_z_mm`` (40 mm) above the table top, as in
:mod:`petri_imitation.robot.placement`. Facing the camera, the NAO's *right* arm works on the
camera's left (x < 0). Each arm is built from the URDF's chain ``torso -> {l,r}_gripper``
(:func:`petri_imitation.robot.urdf.load_chain`): joint origins, axes and limits (``range``) as
the file gives them, its velocity limits kept for the controller (:mod:`.arm`). The URDF's 78
meshes are not shipped; links are capsules and boxes of the NAO's sizes, with the link masses
below (gravity-compensated, ``gravcomp``: the NAO's motors hold their own arm). Robot links do not
collide (the 2D NAO's do not either); only the fingertip of a tapping hand does (:mod:`.hand`).

Hands: each hand (the person's, and one per NAO arm) has a *grip* body, a mocap body the
simulation moves (the person's directly; a NAO arm's to its simulated fingertip point every control
step), and one inactive weld per block, switched on while the hand is closed (:mod:`.hand`).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ...robot.kinematics import ArmSide
from ...robot.urdf import UrdfChain, load_chain
from ...world.camera import ROBOT_RGB, RULER_RGB, SKIN_RGB, TABLE_RGB, WALL_RGB, RulerMarks
from ...world.layout import BLOCK_DEPTH_MM, BLOCK_RESTITUTION, TABLE_HALF_WIDTH_MM, WOOD_FRICTION, BlockSpec

__all__ = ["ARM_SIDES", "BLOCK_FRONT_MM", "CameraSpec", "HANDS", "NaoStance", "SceneSpec", "TABLE_THICKNESS_MM",
           "arm_chain", "build_mjcf", "default_urdf"]

BLOCK_FRONT_MM = BLOCK_DEPTH_MM / 2
"""The blocks' front faces stand this far in front of their plane Y = 0."""
TABLE_THICKNESS_MM = 30.0
TABLE_FRONT_MM = BLOCK_FRONT_MM + 5.0
"""The table's front face (where the ruler is) lies this far in front of the blocks' plane."""
TABLE_BACK_MM = 90.0
FLOOR_Z_MM = -293.0
"""The floor under the table (the NAO's feet; a block falling off the table lands here)."""
ARM_SIDES: tuple[ArmSide, ...] = ("left", "right")
"""The NAO's own arm names (its left arm works on the camera's right)."""
HANDS = ("person", "nao_left", "nao_right")
"""The hands that can grip: the person's and the NAO's two."""
_URDF_PREFIX = {"left": ("L", "l"), "right": ("R", "r")}
_LINK_MASS_KG = {"ShoulderPitch": 0.07, "ShoulderRoll": 0.16, "ElbowYaw": 0.06, "ElbowRoll": 0.08, "WristYaw": 0.19}


def default_urdf() -> Path | None:
    """The NAO V5 URDF: ``$PETRI_IMITATION_NAO_URDF``, else ``../shared/data/nao/naoV50_nao.urdf`` beside the
    project, when it exists (None otherwise; then the arms come from the hand-written kinematics' figures)."""
    env = os.environ.get("PETRI_IMITATION_NAO_URDF")
    candidates = [Path(env)] if env else []
    root = Path(__file__).resolve().parents[3]
    candidates += [root.parent / "shared" / "data" / "nao" / "naoV50_nao.urdf",
                   Path("/work/shared/data/nao/naoV50_nao.urdf")]
    return next((p for p in candidates if p.is_file()), None)


def arm_chain(urdf: Path, side: str) -> UrdfChain:
    """The URDF chain of the NAO's ``side`` arm, torso to the gripper point (the hand joint kept fixed)."""
    upper, lower = _URDF_PREFIX[side]
    return load_chain(urdf, "torso", f"{lower}_gripper", treat_as_fixed=[f"{upper}Hand"])


@dataclass(frozen=True)
class NaoStance:
    """Where the NAO stands: its torso origin ``depth_mm`` behind the blocks' plane, ``table_z_mm`` above
    the table top (negative: the table is below the torso), ``midline_x_mm`` along the row."""

    depth_mm: float = 140.0
    table_z_mm: float = -40.0
    midline_x_mm: float = 0.0

    def torso_point_mm(self, x_mm: float, y_mm: float, depth_mm: float = 0.0) -> np.ndarray:
        """A world point (x, y, and ``depth_mm`` behind the plane) in the NAO's torso frame (x forward, y left)."""
        return np.array([self.depth_mm - depth_mm, x_mm - self.midline_x_mm, self.table_z_mm + y_mm])


@dataclass(frozen=True)
class CameraSpec:
    """The fixed camera: ``distance_mm`` in front of the blocks' plane, ``height_mm`` above the table top,
    looking straight along +Y; ``mm_per_px`` at the blocks' plane; ``table_row`` the row of the table top;
    ``width_px`` x ``height_px``. A pinhole with its principal point shifted (a shift lens) so that it can
    look level at the table and still frame the blocks above it, as the 2D camera does."""

    distance_mm: float = 1500.0
    height_mm: float = 20.0
    mm_per_px: float = 1.5
    table_row: float = 220.0
    width_px: int = 320
    height_px: int = 240

    @property
    def focal_px(self) -> float:
        return self.distance_mm / self.mm_per_px

    @property
    def principal_offset_px(self) -> float:
        """Rows the principal point lies below the image centre (MuJoCo's ``principalpixel`` y, negated)."""
        cy = self.table_row - self.focal_px * self.height_mm / self.distance_mm
        return cy - self.height_px / 2


@dataclass(frozen=True)
class SceneSpec:
    """What to build: ``blocks`` (specs by name) at ``x_mm`` (centres, on the table), the NAO's ``stance``,
    the ``camera``, the ``urdf`` (None: no NAO), the ``ruler``, ``timestep_s``."""

    blocks: Mapping[str, BlockSpec]
    x_mm: Mapping[str, float]
    stance: NaoStance = NaoStance()
    camera: CameraSpec = CameraSpec()
    urdf: Path | None = None
    ruler: RulerMarks = RulerMarks()
    timestep_s: float = 1 / 480


def _rgba(rgb: tuple[int, int, int], alpha: float = 1.0) -> str:
    return " ".join(f"{c / 255:.4f}" for c in rgb) + f" {alpha}"


def _m(*mm: float) -> str:
    return " ".join(f"{v / 1000:.6g}" for v in mm)


def _table(ruler: RulerMarks) -> list[str]:
    half_depth = (TABLE_BACK_MM + TABLE_FRONT_MM) / 2
    centre_y = (TABLE_BACK_MM - TABLE_FRONT_MM) / 2
    parts = [f'<geom name="table" type="box" pos="{_m(0, centre_y, -TABLE_THICKNESS_MM / 2)}" '
             f'size="{_m(TABLE_HALF_WIDTH_MM, half_depth, TABLE_THICKNESS_MM / 2)}" rgba="{_rgba(TABLE_RGB)}" '
             f'friction="{WOOD_FRICTION} 0.005 0.0001" material="matte"/>',
             f'<geom name="floor" type="plane" pos="{_m(0, 0, FLOOR_Z_MM)}" size="2 2 0.1" rgba="0.45 0.42 0.4 1"/>',
             f'<geom name="wall" type="box" pos="{_m(0, 600, 0)}" size="{_m(2000, 10, 2000)}" '
             f'rgba="{_rgba(WALL_RGB)}" contype="0" conaffinity="0" material="matte"/>']
    half = ruler.width_mm / 2
    for k, x in enumerate(ruler.positions_mm()):
        bottom = ruler.centre_bottom_mm if x == 0 else ruler.bottom_mm
        mid, size = (ruler.top_mm + bottom) / 2, (ruler.top_mm - bottom) / 2
        parts.append(f'<geom name="mark{k}" type="box" pos="{_m(x, -TABLE_FRONT_MM - 0.3, mid)}" '
                     f'size="{_m(half, 0.3, size)}" rgba="{_rgba(RULER_RGB)}" contype="0" conaffinity="0" '
                     'material="matte"/>')
    return parts


def _block(name: str, spec: BlockSpec, x_mm: float) -> str:
    mass = spec.mass_g / 1000
    return (f'<body name="{name}" pos="{_m(x_mm, 0, spec.height_mm / 2)}"><freejoint name="{name}"/>'
            f'<geom name="{name}" type="box" size="{_m(spec.width_mm / 2, BLOCK_DEPTH_MM / 2, spec.height_mm / 2)}" '
            f'mass="{mass:.6g}" rgba="{_rgba(spec.rgb)}" friction="{WOOD_FRICTION} 0.005 0.0001" '
            f'solref="0.004 1" solimp="0.95 0.99 0.001" material="matte"/></body>')


def _grip_bodies() -> list[str]:
    """The grip (mocap) bodies: the person's with its visible hand, the NAO's invisible ones."""
    skin = _rgba(SKIN_RGB)
    person = (f'<body name="grip_person" mocap="true" pos="{_m(0, -80, 250)}">'
              f'<geom name="tip_person" type="sphere" size="{_m(9)}" rgba="{skin}" contype="0" conaffinity="0"/>'
              f'<geom type="box" pos="{_m(0, -30, 34)}" size="{_m(26, 22, 12)}" rgba="{skin}" contype="0" '
              'conaffinity="0" material="matte"/>'
              f'<geom type="capsule" fromto="{_m(0, -40, 40, 60, -260, 420)}" size="{_m(24)}" rgba="{skin}" '
              'contype="0" conaffinity="0" material="matte"/></body>')
    robots = [f'<body name="grip_nao_{side}" mocap="true" pos="{_m(0, 0, 400)}">'
              f'<geom name="tip_nao_{side}" type="sphere" size="{_m(9)}" rgba="1 1 1 0" contype="0" '
              'conaffinity="0" group="3"/></body>' for side in ARM_SIDES]
    return [person, *robots]


def _arm(chain: UrdfChain, side: str) -> str:
    """Nested bodies of one arm from its URDF chain: a body per moving joint, capsules along the links."""
    white = _rgba(ROBOT_RGB)
    opened: list[str] = []
    closing = 0
    for k, joint in enumerate(chain.joints):
        suffix = joint.name[1:]
        nxt = chain.joints[k + 1] if k + 1 < len(chain.joints) else None
        link = np.asarray(nxt.xyz_mm if nxt is not None else (0.0, 0.0, 0.0))
        if not joint.moves:
            opened.append(f'<site name="gripper_{side}" pos="{_m(*joint.xyz_mm)}" size="0.004"/>')
            continue
        rpy = " ".join(f"{v:.6g}" for v in joint.rpy)
        opened.append(f'<body name="{joint.child}" pos="{_m(*joint.xyz_mm)}" euler="{rpy}" gravcomp="1">'
                      f'<joint name="{joint.name}" axis="{" ".join(f"{a:g}" for a in joint.axis)}" '
                      f'range="{joint.lower:.6g} {joint.upper:.6g}" damping="0.5" armature="0.01"/>'
                      f'<inertial pos="{_m(*(link / 2))}" mass="{_LINK_MASS_KG.get(suffix, 0.05)}" '
                      'diaginertia="2e-5 2e-5 2e-5"/>')
        closing += 1
        if np.linalg.norm(link) > 1.0:
            opened.append(f'<geom type="capsule" fromto="0 0 0 {_m(*link)}" size="{_m(16)}" rgba="{white}" '
                          'contype="0" conaffinity="0" material="matte"/>')
        if suffix == "WristYaw":
            opened.append(f'<geom type="box" pos="{_m(32, 0, -6)}" size="{_m(30, 14, 18)}" rgba="{white}" '
                          'contype="0" conaffinity="0" material="matte"/>')
    return "".join(opened) + "</body>" * closing


def _nao(spec: SceneSpec) -> tuple[list[str], list[str]]:
    """The NAO's bodies (torso, head, two arms) and its position actuators."""
    assert spec.urdf is not None
    stance, white = spec.stance, _rgba(ROBOT_RGB)
    grey = _rgba((150, 150, 156))
    # facing the camera (torso x = -Y): a -90 degree turn about Z
    parts = [f'<body name="torso" pos="{_m(stance.midline_x_mm, stance.depth_mm, -stance.table_z_mm)}" '
             'quat="0.7071068 0 0 -0.7071068">',
             f'<geom type="box" pos="{_m(-5, 0, 20)}" size="{_m(40, 60, 75)}" rgba="{white}" contype="0" '
             'conaffinity="0" material="matte"/>',
             f'<geom type="sphere" pos="{_m(0, 0, 190)}" size="{_m(58)}" rgba="{white}" contype="0" conaffinity="0" '
             'material="matte"/>',
             f'<geom type="capsule" fromto="{_m(0, 0, 100, 0, 0, 130)}" size="{_m(14)}" rgba="{grey}" contype="0" '
             'conaffinity="0"/>',
             f'<geom type="box" pos="{_m(-10, 0, -110)}" size="{_m(35, 55, 40)}" rgba="{grey}" contype="0" '
             'conaffinity="0" material="matte"/>']
    actuators = []
    for side in ARM_SIDES:
        chain = arm_chain(spec.urdf, side)
        parts.append(_arm(chain, side))
        for joint in chain.moving:
            actuators.append(f'<position name="{joint.name}" joint="{joint.name}" kp="400" dampratio="1" '
                             f'ctrlrange="{joint.lower:.6g} {joint.upper:.6g}"/>')
    parts.append("</body>")
    return parts, actuators


def _camera(camera: CameraSpec) -> str:
    return (f'<camera name="front" pos="{_m(0, -camera.distance_mm, camera.height_mm)}" xyaxes="1 0 0 0 0 1" '
            f'resolution="{camera.width_px} {camera.height_px}" sensorsize="{camera.width_px} {camera.height_px}" '
            f'focalpixel="{camera.focal_px:.6g} {camera.focal_px:.6g}" '
            f'principalpixel="0 {-camera.principal_offset_px:.6g}"/>')


def build_mjcf(spec: SceneSpec) -> str:
    """The scene's MJCF (see the module docstring)."""
    world = _table(spec.ruler)
    world += [_block(name, spec.blocks[name], spec.x_mm[name]) for name in spec.x_mm]
    world += _grip_bodies()
    world.append(_camera(spec.camera))
    actuators: list[str] = []
    if spec.urdf is not None:
        nao, actuators = _nao(spec)
        world += nao
    welds = [f'<weld name="grip_{hand}_{block}" body1="grip_{hand}" body2="{block}" active="false" '
             'solref="0.01 1"/>' for hand in HANDS for block in spec.x_mm]
    restitution = max(BLOCK_RESTITUTION, 0.0)  # MuJoCo contacts are inelastic at solref damping ratio 1
    del restitution
    return (
        '<mujoco model="nao_table">'
        '<compiler angle="radian" eulerseq="XYZ" autolimits="true"/>'
        f'<option timestep="{spec.timestep_s:.6g}" integrator="implicitfast" gravity="0 0 -9.81" cone="elliptic" '
        'impratio="5"/>'
        '<visual><headlight ambient="0.45 0.45 0.45" diffuse="0.5 0.5 0.5" specular="0 0 0"/>'
        f'<global offwidth="{max(640, spec.camera.width_px)}" offheight="{max(480, spec.camera.height_px)}"/>'
        '<quality shadowsize="0"/></visual>'
        '<asset><material name="matte" specular="0" shininess="0" reflectance="0"/></asset>'
        '<worldbody><light directional="true" pos="0 -1 2" dir="0 0.4 -1" diffuse="0.25 0.25 0.25" '
        'castshadow="false"/>'
        + "".join(world)
        + "</worldbody>"
        + (f"<actuator>{''.join(actuators)}</actuator>" if actuators else "")
        + f"<equality>{''.join(welds)}</equality>"
        + "</mujoco>"
    )
