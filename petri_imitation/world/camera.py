"""A side-view camera of the block world: RGB frames with a real camera's seeded perturbations.

The camera looks at the table from the front, square pixels, no perspective (the thesis's
camera stood at a fixed distance; no pose estimation). :class:`CameraCalibration` maps
millimetres to pixels: ``u = u0 + x_mm / mm_per_px`` (columns, to the right) and
``v = v0 - y_mm / mm_per_px`` (rows, downwards), pixel centres at integer (u, v). By default
320 x 240 pixels span x = -240..+240 mm and y = -30..+330 mm (1.5 mm per pixel), and the
table top (y = 0) is row 220.

A frame is drawn with OpenCV: a textured wall, the table's wooden front with a ruler of dark
marks on it (:class:`RulerMarks`: every 25 mm, the mark at x = 0 longer; the pattern a robot
calibrates itself from), the blocks as
solid polygons (their true corners) and the hands in front of them (skin colour; a robot hand
in white). Then the
perturbations of :class:`Perturbations` are applied, each strength drawn uniformly from zero
to its maximum times ``perturb`` (seeded by the camera's ``random_state`` and the frame index):

- ``gradient``: illumination ramp, brightness ``1 + g * r`` with ``r`` from -1 to +1 across the
  frame in a random direction (max 0.3);
- ``dark``: with probability 0.05 the frame is at half brightness (strength 0.5 * perturb);
- ``cast``: one channel (``Frame.cast_channel``) shifted by up to +-20 grey levels;
- ``blur``: Gaussian blur with an odd kernel up to 5 pixels;
- ``noise``: Gaussian sensor noise with standard deviation up to 8 grey levels.

The hand occludes blocks for real: ``Frame.occlusion`` is the fraction of each block's pixels
that the hand covers, and ``Frame.occluded`` lists the blocks covered beyond
``occlusion_threshold``.

A camera can be broken on purpose (``fault``, to check that the robot notices): ``"frozen"``
repeats its first image for ever, ``"blank"`` gives uniform grey images.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import cv2
import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import WorldError
from .physics import BlockWorld

__all__ = [
    "MAX_FPS", "MAX_PERTURB", "CAMERA_FAULTS", "Camera", "CameraCalibration", "Frame", "Perturbations", "RulerMarks",
    "SKIN_RGB", "ROBOT_RGB",
    "WALL_RGB", "TABLE_RGB", "RULER_RGB",
]

#: The fastest camera (frames a second) and the strongest perturbation scale a :class:`Camera` takes.
MAX_FPS = 240.0
MAX_PERTURB = 3.0

CAMERA_FAULTS = ("frozen", "blank")
"""Ways a camera can be broken on purpose: the first image for ever, or uniform grey."""

SKIN_RGB = (224, 172, 140)
ROBOT_RGB = (228, 228, 232)
"""The NAO's white plastic hand."""
WALL_RGB = (205, 208, 200)
TABLE_RGB = (150, 128, 104)
RULER_RGB = (62, 54, 48)
"""The ruler marks on the table's front: dark, nearly neutral (never taken for a block's colour)."""
_SHIFT = 4  # OpenCV fixed-point bits for sub-pixel polygon corners
_CHANNELS = ("r", "g", "b")


@dataclass(frozen=True)
class CameraCalibration:
    """Pixels from millimetres: ``u = u0 + x / mm_per_px``, ``v = v0 - y / mm_per_px``.

    ``origin_px`` = (u0, v0) is the pixel of the world point (0, 0), the table top's centre.
    """

    width_px: int = 320
    height_px: int = 240
    mm_per_px: float = 1.5
    origin_px: tuple[float, float] = (160.0, 220.0)

    @classmethod
    def for_size(cls, width_px: int, height_px: int) -> CameraCalibration:
        """The default field of view (480 x 360 mm) at another frame size."""
        if width_px < 16 or height_px < 12:
            raise WorldError(f"frame size {width_px} x {height_px} is too small (at least 16 x 12 pixels)")
        scale = 480.0 / width_px
        return cls(width_px, height_px, scale, (width_px / 2, height_px - 30.0 / scale - 0.0))

    @property
    def table_top_v(self) -> float:
        """The row of the table top (y = 0)."""
        return self.origin_px[1]

    def to_px(self, x_mm: ArrayLike, y_mm: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Pixel coordinates (u, v) of world points in mm (arrays broadcast)."""
        u = self.origin_px[0] + np.asarray(x_mm, dtype=float) / self.mm_per_px
        v = self.origin_px[1] - np.asarray(y_mm, dtype=float) / self.mm_per_px
        return u, v

    def to_mm(self, u_px: ArrayLike, v_px: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """World points (x, y) in mm of pixel coordinates (the inverse of :meth:`to_px`)."""
        x = (np.asarray(u_px, dtype=float) - self.origin_px[0]) * self.mm_per_px
        y = (self.origin_px[1] - np.asarray(v_px, dtype=float)) * self.mm_per_px
        return x, y


@dataclass(frozen=True)
class RulerMarks:
    """Dark marks on the table's front edge, a known pattern to calibrate a camera from.

    A mark every ``spacing_mm`` along x (at x = k * spacing for every k whose mark lies within
    ``extent_mm`` of the centre), each ``width_mm`` wide, from ``top_mm`` to ``bottom_mm``
    (y, below the table top); the mark at x = 0 runs down to ``centre_bottom_mm``.
    """

    spacing_mm: float = 25.0
    extent_mm: float = 300.0
    width_mm: float = 2.0
    top_mm: float = -3.0
    bottom_mm: float = -12.0
    centre_bottom_mm: float = -22.0

    def positions_mm(self) -> list[float]:
        """The x of every mark, left to right."""
        count = int(self.extent_mm // self.spacing_mm)
        return [k * self.spacing_mm for k in range(-count, count + 1)]


@dataclass(frozen=True)
class Perturbations:
    """The largest strength of each perturbation at ``perturb = 1`` (see the module docstring)."""

    noise_sd: float = 8.0
    blur_kernel_px: int = 5
    gradient: float = 0.3
    cast_levels: float = 20.0
    dark_probability: float = 0.05
    dark_drop: float = 0.5


@dataclass(frozen=True)
class Frame:
    """One camera frame.

    ``image``: RGB uint8, shape (H, W, 3); ``index``: frame number; ``time_s``: world time;
    ``perturbations``: name -> strength applied (``noise`` sd in grey levels, ``blur`` kernel
    in px, ``gradient`` fraction, ``cast`` signed grey levels on ``cast_channel``, ``dark``
    brightness drop); ``occlusion``: block -> fraction of its pixels the hand covers;
    ``occluded``: the blocks covered beyond the camera's threshold; ``hand_px``: the hand
    point (u, v).
    """

    image: NDArray[np.uint8]
    index: int
    time_s: float
    perturbations: dict[str, float]
    cast_channel: str
    occlusion: dict[str, float]
    occluded: tuple[str, ...]
    hand_px: tuple[float, float]
    block_masks: dict[str, NDArray[np.bool_]] = field(repr=False, default_factory=dict)


def _poly(calibration: CameraCalibration, points_mm: ArrayLike) -> NDArray[np.int32]:
    points = np.asarray(points_mm, dtype=float).reshape(-1, 2)
    u, v = calibration.to_px(points[:, 0], points[:, 1])
    return np.round(np.column_stack([u, v]) * (1 << _SHIFT)).astype(np.int32)


def _hand_polygons_mm(x: float, y: float, half_width_mm: float) -> list[NDArray[np.float64]]:
    """Palm above the grasp point, two fingers down the sides, forearm up and to the right (mm).

    The fingers' inner edges stand 1 mm clear of a held block's sides, so holding a block does
    not by itself count as occluding it; the palm and forearm occlude what they pass in front of.
    """
    top = y + 20.0
    inner = half_width_mm + 1.0
    palm = np.array(
        [(x - inner - 6, top + 4), (x + inner + 6, top + 4), (x + inner + 2, top + 26), (x - inner + 4, top + 30)]
    )
    left = np.array([(x - inner - 7, top + 6), (x - inner, top + 6), (x - inner, y - 6), (x - inner - 5, y - 8)])
    right = np.array([(x + inner, top + 6), (x + inner + 7, top + 6), (x + inner + 5, y - 2), (x + inner, y - 4)])
    arm = np.array([(x - 14, top + 22), (x + 20, top + 22), (x + 140, top + 400), (x + 100, top + 400)])
    return [arm, palm, left, right]


class Camera:
    """Renders :class:`Frame` s of a :class:`BlockWorld` (see the module docstring).

    ``fps``: frames per second an episode recorder takes; ``perturb``: scales every
    perturbation (0 = clean frames, 1 = the full mix); ``random_state``: seeds perturbations
    and the wall texture; ``occlusion_threshold``: fraction of a block's pixels the hand must
    cover to count it occluded; ``ruler``: the marks on the table's front (None: a plain table).
    """

    def __init__(
        self,
        calibration: CameraCalibration | None = None,
        *,
        fps: float = 6.0,
        perturb: float = 1.0,
        random_state: int = 0,
        perturbations: Perturbations | None = None,
        occlusion_threshold: float = 0.02,
        ruler: RulerMarks | None = RulerMarks(),
        fault: str | None = None,
    ) -> None:
        if fault is not None and fault not in CAMERA_FAULTS:
            raise WorldError(f"camera fault {fault!r} is not one of {', '.join(CAMERA_FAULTS)}")
        self.fault = fault
        self._frozen: NDArray[np.uint8] | None = None
        if not (0 < fps <= MAX_FPS):
            raise WorldError(f"fps = {fps!r} must be in (0, {MAX_FPS:g}]")
        if not (0 <= perturb <= MAX_PERTURB):
            raise WorldError(f"perturb = {perturb!r} must be in [0, {MAX_PERTURB:g}]")
        self.calibration = calibration or CameraCalibration()
        self.fps = float(fps)
        self.perturb = float(perturb)
        self.random_state = int(random_state)
        self.perturbations = perturbations or Perturbations()
        self.occlusion_threshold = float(occlusion_threshold)
        self.ruler = ruler
        self._background = self._make_background()
        h, w = self.calibration.height_px, self.calibration.width_px
        vv, uu = np.mgrid[0:h, 0:w].astype(np.float32)
        self._grid = (uu - np.float32(w / 2), vv - np.float32(h / 2))
        self._count = 0

    def _make_background(self) -> NDArray[np.uint8]:
        cal = self.calibration
        rng = np.random.default_rng([self.random_state, 7])
        h, w = cal.height_px, cal.width_px
        coarse = rng.normal(0.0, 6.0, (max(2, h // 16), max(2, w // 16)))
        texture = cv2.resize(coarse, (w, h), interpolation=cv2.INTER_CUBIC) + rng.normal(0.0, 1.5, (h, w))
        image = np.empty((h, w, 3), dtype=np.float64)
        image[:] = WALL_RGB
        image += texture[..., None]
        top = int(round(cal.table_top_v))
        if top < h:
            rows = np.arange(h - max(top, 0))
            grain = 8.0 * np.sin(rows * 1.7 + rng.uniform(0, 6))[:, None] + rng.normal(0.0, 3.0, (len(rows), w))
            image[max(top, 0) :] = np.asarray(TABLE_RGB, dtype=float) + grain[..., None]
            image[max(top, 0)] = (95, 80, 66)  # the table's top edge
        background = np.clip(image, 0, 255).astype(np.uint8)
        if self.ruler is not None:
            self._draw_ruler(background, self.ruler)
        return background

    def _draw_ruler(self, image: NDArray[np.uint8], ruler: RulerMarks) -> None:
        half = ruler.width_mm / 2
        for x in ruler.positions_mm():
            bottom = ruler.centre_bottom_mm if x == 0 else ruler.bottom_mm
            corners = [(x - half, ruler.top_mm), (x + half, ruler.top_mm), (x + half, bottom), (x - half, bottom)]
            cv2.fillPoly(image, [_poly(self.calibration, corners)], RULER_RGB, lineType=cv2.LINE_AA, shift=_SHIFT)

    # ---- drawing ----------------------------------------------------------------------

    def _draw_blocks(self, image: NDArray[np.uint8], world: BlockWorld) -> dict[str, NDArray[np.bool_]]:
        masks = {}
        h, w = image.shape[:2]
        for name, block in world.blocks.items():
            # OpenCV fills every pixel the outline touches: move the sides in by half a pixel
            poly = _poly(self.calibration, block.corners_mm(inset_mm=0.5 * self.calibration.mm_per_px))
            colour = tuple(int(c) for c in block.spec.rgb)
            cv2.fillPoly(image, [poly], colour, lineType=cv2.LINE_AA, shift=_SHIFT)
            edge = tuple(int(c * 0.7) for c in colour)
            cv2.polylines(image, [poly], True, edge, 1, lineType=cv2.LINE_AA, shift=_SHIFT)
            mask = np.zeros((h, w), dtype=np.uint8)
            cv2.fillPoly(mask, [poly], 1, shift=_SHIFT)
            masks[name] = mask.astype(bool)
        return masks

    def _draw_hands(self, image: NDArray[np.uint8], world: BlockWorld) -> NDArray[np.bool_]:
        mask = np.zeros(image.shape[:2], dtype=np.uint8)
        for hand in world.hands.values():
            x, y = hand.position_mm
            half = world.block(hand.held).spec.width_mm / 2 if hand.held else 20.0
            polys = [_poly(self.calibration, p) for p in _hand_polygons_mm(x, y, half)]
            base = SKIN_RGB if hand.kind == "human" else ROBOT_RGB
            side = tuple(int(c * 0.94) for c in base)
            for poly, shade in zip(polys, [side, base, side, side], strict=True):
                cv2.fillPoly(image, [poly], shade, lineType=cv2.LINE_AA, shift=_SHIFT)
                cv2.fillPoly(mask, [poly], 1, shift=_SHIFT)
        return mask.astype(bool)

    def render_clean(
        self, world: BlockWorld
    ) -> tuple[NDArray[np.uint8], dict[str, float], dict[str, NDArray[np.bool_]]]:
        """The unperturbed image, each block's occluded fraction and each block's full mask (before the hand)."""
        image = self._background.copy()
        masks = self._draw_blocks(image, world)
        hand = self._draw_hands(image, world)
        occlusion = {}
        for name, mask in masks.items():
            area = int(mask.sum())
            occlusion[name] = float((mask & hand).sum() / area) if area else 1.0
        return image, occlusion, masks

    # ---- perturbations -----------------------------------------------------------------

    def _sample(self, rng: np.random.Generator) -> tuple[dict[str, float], str, float]:
        p, cfg = self.perturb, self.perturbations
        half_max = int(math.floor((cfg.blur_kernel_px - 1) * p / 2 + 1e-9))  # odd kernels 1, 3, .., 1 + 2 * half_max
        kernel = 1 + 2 * int(rng.integers(0, half_max + 1))
        strengths = {
            "gradient": float(rng.uniform(0, cfg.gradient * p)),
            "dark": float(cfg.dark_drop * min(p, 1.0)) if rng.random() < cfg.dark_probability and p > 0 else 0.0,
            "cast": float(rng.uniform(-cfg.cast_levels * p, cfg.cast_levels * p)),
            "blur": float(kernel if kernel > 1 else 0),
            "noise": float(rng.uniform(0, cfg.noise_sd * p)),
        }
        channel = _CHANNELS[int(rng.integers(3))]
        direction = float(rng.uniform(0, 2 * math.pi))
        return strengths, channel, direction

    def _apply(
        self,
        image: NDArray[np.uint8],
        strengths: dict[str, float],
        channel: str,
        direction: float,
        rng: np.random.Generator,
    ) -> NDArray[np.uint8]:
        h, w = image.shape[:2]
        out = image.astype(np.float32)
        if strengths["gradient"]:
            uu, vv = self._grid
            ramp = uu * math.cos(direction) + vv * math.sin(direction)
            ramp /= max(float(np.abs(ramp).max()), 1.0)
            out *= (1.0 + strengths["gradient"] * ramp)[..., None]
        out *= 1.0 - strengths["dark"]
        out[..., _CHANNELS.index(channel)] += strengths["cast"]
        if strengths["blur"]:
            k = int(strengths["blur"])
            out = np.asarray(cv2.GaussianBlur(out, (k, k), 0), dtype=np.float32)
        if strengths["noise"]:
            out += rng.standard_normal(out.shape, dtype=np.float32) * np.float32(strengths["noise"])
        return np.clip(np.rint(out), 0, 255).astype(np.uint8)

    def perturbed(self, image: NDArray[np.uint8], index: int) -> tuple[NDArray[np.uint8], dict[str, float], str]:
        """``image`` (a clean frame number ``index``, RGB uint8 (H, W, 3), this camera's size) as this camera
        gives it: its seeded perturbations applied, then its ``fault``; with the strengths and the cast channel.
        The 3D camera perturbs its rendered frames with this too."""
        rng = np.random.default_rng([self.random_state, 1, int(index)])
        strengths, channel, direction = self._sample(rng)
        if self.perturb > 0:
            image = self._apply(image, strengths, channel, direction, rng)
        if self.fault == "blank":
            image = np.full_like(image, 128)
        elif self.fault == "frozen":
            if self._frozen is None:
                self._frozen = image
            image = self._frozen.copy()
        return image, strengths, channel

    # ---- frames ------------------------------------------------------------------------

    def render(self, world: BlockWorld, index: int | None = None) -> Frame:
        """Frame number ``index`` (default: the next in this camera's count) of ``world`` as it is now."""
        if index is None:
            index = self._count
        self._count = index + 1
        image, occlusion, masks = self.render_clean(world)
        image, strengths, channel = self.perturbed(image, index)
        occluded = tuple(sorted(n for n, f in occlusion.items() if f > self.occlusion_threshold))
        strengths["occlusion"] = max(occlusion.values(), default=0.0)
        u, v = self.calibration.to_px(*world.hand.position_mm)
        return Frame(
            image, int(index), world.time_s, strengths, channel, occlusion, occluded, (float(u), float(v)), masks
        )
