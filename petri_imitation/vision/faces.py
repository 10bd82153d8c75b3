"""A 3D-specific perception step: a block's turn about the vertical, read from the end faces a level camera sees.

In the 2D world and in 3D with a block square to the camera and on its axis, the camera sees one face of each block.
A block turned about the vertical by ``psi`` also shows an end face, at the end that turned towards the camera, lit
darker than its front face (the 3D camera's light comes from the camera: a face is the brighter the more it faces
it). Seen from a camera at ``x0`` a distance ``Z`` in front, an end at ``x`` is seen along the angle ``theta =
atan((x - x0) / Z)``, and its end face (the block's depth ``D`` deep) shows ``D sin(psi + theta)`` wide at the left
end, ``-D sin(psi + theta)`` at the right, when that is positive. So even a square block off the camera's axis
shows a sliver of its end face (the one towards the axis), and a block on the axis shows none until it turns past
``theta`` at its end: 1.5 degrees for an 80 mm bar 1.5 m away.

**Reading an end face under a pixel wide** (:func:`end_faces`). Per row of the block, near each end, every pixel
``p`` is a mix of the front face's colour ``F``, the end face's ``k F`` (the same paint, less light: the illumination
flattened, each channel is scaled alike) and the background's ``B``, measured in the same row beyond the end: ``p -
B = alpha (F - B) + beta B`` with ``alpha = a + k b``, ``beta = -(1 - k) b`` (``a``, ``b``: the fractions of the
pixel the front and the end face cover), solved by least squares on the three channels. ``alpha - beta = a + b`` is
how much of the pixel the block covers, and ``-beta`` the end face's darkness; both are linear in the pixels, so
blur, pixel edges and noise (summed over the end's columns and taken as the median over rows) do not bias them. The
end face's width is the darkness summed over the end divided by ``1 - k``: ``k`` is read where the end face is wide
enough to show pixels of its own, else the value :func:`learn_face_model` learned from the slivers of square blocks.

**What is learned** (:func:`learn_face_model`, from demonstration frames, in which the person sets blocks down
square): over the resting blocks seen, the block's whole width (front face and sliver) grows with its sliver's
darkness by ``1 / (1 - k)`` (one ``k`` for the scene's light), and the slivers' widths, as ``tan(theta)`` at their
ends' x, lie on a line: the camera's ``x0`` and ``Z`` (:class:`FaceModel`). ``D``, which a camera level with the
table cannot see, is taken to be the block's learned height (true of the toy blocks, each 40 mm deep; an
assumption, named here).

The sign is the world's: positive when the block's right end has turned away from the camera (its left end face
shows), as MuJoCo's turn about the vertical axis. Only :class:`~.perceiver.CameraPerceiver` uses it, once
:meth:`~.perceiver.CameraPerceiver.learn_turn` has learned its :class:`FaceModel` (the 3D world; ``read_turn``
without it is refused).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray

from .errors import VisionError

__all__ = ["EndFaces", "FaceModel", "FaceSample", "end_faces", "learn_face_model", "turn_from_end_faces"]

#: Columns inside the block's mask at each end that the end's sum starts from (the front face, fully covered).
INNER_PX = 3
#: Columns of background, beyond the end, that give ``B`` (started 3 columns out, clear of the edge's blur).
BACKGROUND_PX = 4
#: The fewest rows of a block that must give both ends for a reading.
MIN_ROWS = 5
#: Darkness (px) under which an end shows no end face: the rims of a square face on the axis read up to 0.16.
MIN_DARK_PX = 0.2
#: A column inside the mask this much darker than the block's middle (brightness ratio) belongs to an end face.
DARKER = 0.85
#: Fewest columns an end face must span (darkness over half of ``1 - k`` each) for ``k`` to be read on it.
WIDE_FACE_PX = 3


@dataclass(frozen=True)
class EndFaces:
    """What :func:`end_faces` reads of one block: the darkness at its ``left_px`` and ``right_px`` ends (px of fully
    dark face, i.e. end-face width times ``1 - k``), ``width_px`` the block's whole width as seen (coverage, px),
    ``dark_left``/``dark_right`` the ``1 - k`` read on a wide end face (None where it is too narrow), ``rows``."""

    left_px: float
    right_px: float
    width_px: float
    dark_left: float | None
    dark_right: float | None
    rows: int


@dataclass(frozen=True)
class FaceModel:
    """Learned by :func:`learn_face_model`: ``dark``, an end face's ``1 - k`` (how much darker than the front face it
    is lit), and the camera's viewpoint: at ``x0_mm`` along the row, ``distance_mm`` in front of the blocks."""

    dark: float
    x0_mm: float
    distance_mm: float

    def view_deg(self, x_mm: float) -> float:
        """The angle (degrees) at which the camera sees a block's end at ``x_mm``: positive right of the camera."""
        return math.degrees(math.atan2(x_mm - self.x0_mm, self.distance_mm))


@dataclass(frozen=True)
class FaceSample:
    """One square block's :class:`EndFaces` in a demonstration frame, with its ends' x (mm), for
    :func:`learn_face_model`; ``name``: the block; ``depth_mm``: the depth taken for it; ``mm_per_px``."""

    name: str
    faces: EndFaces
    left_mm: float
    right_mm: float
    depth_mm: float
    mm_per_px: float


def _background(image: NDArray[np.float64], row: int, outer: int, step: int, beside: NDArray[np.bool_],
                width: int) -> NDArray[np.float64] | None:
    """The background's colour beyond an end (3 columns out, clear of the edge's blur), or None if another block
    stands there."""
    columns = [outer + step * k for k in range(3, 3 + BACKGROUND_PX)]
    columns = [c for c in columns if 0 <= c < width and not beside[row, c]]
    return np.median(image[row, columns], axis=0) if len(columns) >= 2 else None


def _side(image: NDArray[np.float64], row: int, inner: int, outer: int, step: int, front: NDArray[np.float64],
          background: NDArray[np.float64], others: NDArray[np.bool_], width: int) -> tuple[float, float, float | None]:
    """One end of one row: (darkness, coverage, both summed over the end's columns, and 1 - k where the face is
    wide enough to read it). Where another block stands beside the end, its colour (the median of its next pixels in
    the row) is a third colour of the mix, and the sum stops at its first pixel."""
    columns, neighbour = [], None
    for c in range(inner, outer + 3 * step, step):
        if not 0 <= c < width:
            break
        columns.append(c)
        if others[row, c]:  # another block beside: the edge pixel mixes its colour in too
            beyond = [c + step * k for k in range(1, 4) if 0 <= c + step * k < width and others[row, c + step * k]]
            neighbour = np.median(image[row, beyond], axis=0) if beyond else image[row, c]
            break
    vectors = [front - background, background] + ([neighbour - background] if neighbour is not None else [])
    basis = np.column_stack(vectors)
    coef = np.linalg.lstsq(basis, (image[row, columns] - background).T, rcond=None)[0]
    alpha, beta = coef[0], coef[1]
    dark, cover = -beta, alpha - beta
    full = (dark / np.maximum(cover, 1e-6))[cover > 0.8]
    dark_wide = None
    solid = np.sort(full[full > 0.5 * float(full.max())]) if len(full) else full
    if neighbour is None and len(full) and float(full.max()) > 0.2 and len(solid) >= WIDE_FACE_PX:
        dark_wide = float(np.median(solid[1:-1] if len(solid) > 2 else solid))
    return float(dark.sum()), float(cover.sum()), dark_wide


_Row = tuple[float, float, float, float | None, float | None]


def _row(image: NDArray[np.float64], hsv: NDArray[np.float64], own: NDArray[np.bool_], beside: NDArray[np.bool_],
         touching: NDArray[np.bool_], row: int) -> _Row | None:
    """One row of :func:`end_faces`: (left darkness, right darkness, whole width, left and right 1 - k or None)."""
    width = own.shape[1]
    saturation, value = hsv[..., 1], hsv[..., 2]
    columns = np.flatnonzero(own[row])
    lo, hi = int(columns[0]), int(columns[-1])
    front = np.median(image[row, lo + INNER_PX: hi - INNER_PX + 1], axis=0)
    paint = float(np.median(saturation[row, lo + INNER_PX: hi - INNER_PX + 1]))
    ends = []
    for edge, step in ((lo, -1), (hi, 1)):
        outer = edge  # a dark end face may lie outside the colour mask: follow the paint's saturation out
        while 0 <= outer + step < width and saturation[row, outer + step] > 0.6 * paint \
                and not beside[row, outer + step]:
            outer += step
        inner = edge - step * INNER_PX  # a wide end face within the mask: start the sum inside it
        while abs(inner - edge) < (hi - lo) // 2 and value[row, inner] < DARKER * value[row, (lo + hi) // 2]:
            inner -= step
        if inner != edge - step * INNER_PX:
            inner -= step * INNER_PX
        ends.append((inner, outer, step, _background(image, row, outer, step, beside, width)))
    known = [b for *_, b in ends if b is not None]
    if not known:
        return None
    (left_in, *_), (right_in, *_) = ends
    left, right = (_side(image, row, inner, outer, step, front, b if b is not None else known[0], touching, width)
                   for inner, outer, step, b in ends)
    between = right_in - left_in - 1  # the columns between the two ends' sums, fully covered
    return left[0], right[0], between + left[1] + right[1], left[2], right[2]


def end_faces(flat: NDArray[np.floating] | NDArray[np.uint8], mask: NDArray[np.uint8],
              others: NDArray[np.uint8] | None = None) -> EndFaces | None:
    """The end faces of the block seen as ``mask`` (H, W, nonzero on it) in ``flat`` (RGB, illumination flattened,
    :func:`.features.flattened`: unclipped, for a white background may read over 255), read to a fraction of a
    pixel (see the module docstring); ``others``: nonzero on every other block. None when under :data:`MIN_ROWS`
    rows give both ends (each row needs the background beyond at least one of them)."""
    own = np.asarray(mask) > 0
    touching = np.zeros_like(own) if others is None else np.asarray(others) > 0
    beside = cv2.dilate(touching.astype(np.uint8), np.ones((3, 3), np.uint8)) > 0
    image = np.asarray(flat, dtype=float)
    hsv = cv2.cvtColor(np.clip(flat, 0, 255).astype(np.uint8), cv2.COLOR_RGB2HSV).astype(float)
    rows = np.flatnonzero(own.sum(axis=1) >= 4 * INNER_PX + 2)[2:-2]  # not the top and bottom rims
    found = [r for r in (_row(image, hsv, own, beside, touching, int(row)) for row in rows) if r is not None]
    if len(found) < MIN_ROWS:
        return None
    left_px, right_px, width_px = (float(v) for v in np.median(np.array([f[:3] for f in found]), axis=0))

    def wide(values: list[float | None]) -> float | None:
        read = [v for v in values if v is not None]
        return float(np.median(read)) if len(read) >= len(found) // 2 else None

    return EndFaces(left_px, right_px, width_px, wide([f[3] for f in found]), wide([f[4] for f in found]),
                    len(found))


def turn_from_end_faces(faces: EndFaces, *, left_mm: float, right_mm: float, mm_per_px: float, depth_mm: float,
                        model: FaceModel) -> float:
    """The turn about the vertical (degrees, the world's sign) of a block whose ends stand at ``left_mm`` and
    ``right_mm`` with ``faces`` (:func:`end_faces`), ``depth_mm`` deep, seen at ``mm_per_px``, by ``model``. When
    neither end shows a face the turn lies between the two ends' view angles; the one nearest 0 is given."""
    theta_left, theta_right = model.view_deg(left_mm), model.view_deg(right_mm)
    darkest = max(faces.left_px, faces.right_px)
    if darkest < MIN_DARK_PX:
        return float(np.clip(0.0, -theta_right, -theta_left))
    on_left = faces.left_px >= faces.right_px
    dark = (faces.dark_left if on_left else faces.dark_right) or model.dark
    shown = min(1.0, darkest / dark * mm_per_px / depth_mm)  # sin(psi + theta), of the end that shows
    seen = math.degrees(math.asin(shown))
    return seen - theta_left if on_left else -seen - theta_right


def learn_face_model(samples: Sequence[FaceSample], *, min_samples: int = 6) -> FaceModel:
    """:class:`FaceModel` from square blocks' end faces (see the module docstring). VisionError when the samples do
    not show it: fewer than ``min_samples``, or no slivers at blocks off the camera's axis to learn the light and
    the viewpoint from."""
    # a square block shows at most one end face: where both ends read dark, the background beyond one was not even
    # (e.g. a shaded arm behind it), and the sample teaches nothing; where the hidden end reads lighter than none,
    # its sliver still tells the view at its end, but its width is not the block's
    samples = [s for s in samples if min(s.faces.left_px, s.faces.right_px) < MIN_DARK_PX]
    if len(samples) < min_samples:
        raise VisionError(f"learning the end faces needs at least {min_samples} resting blocks seen square with at "
                          f"most one end face, got {len(samples)}")
    even = [s for s in samples if min(s.faces.left_px, s.faces.right_px) > -MIN_DARK_PX]
    names = sorted({s.name for s in even})
    darkness = np.array([max(s.faces.left_px, s.faces.right_px) for s in even])
    if len(even) < min_samples or float(np.ptp(darkness)) < 0.3:
        raise VisionError("learning the end faces needs square blocks both on and off the camera's axis (their "
                          f"slivers of end face); the darkest sliver seen is {float(darkness.max(initial=0.0)):.2f} px")
    # whole width = the block's front face width + the sliver's width (darkness / dark): one slope, a width a block
    design = np.zeros((len(even), len(names) + 1))
    for i, s in enumerate(even):
        design[i, names.index(s.name)] = 1.0
        design[i, -1] = darkness[i]
    widths = np.array([s.faces.width_px for s in even])
    slope = float(np.linalg.lstsq(design, widths, rcond=None)[0][-1])
    if not 1.05 < slope < 20.0:
        raise VisionError(f"learning the end faces: the blocks' widths do not grow with their slivers (slope "
                          f"{slope:.2f}); the light cannot be learned from these frames")
    dark = 1.0 / slope
    xs, tans = [], []
    for s in samples:
        shade = max(s.faces.left_px, s.faces.right_px)
        if shade < 2 * MIN_DARK_PX:
            continue
        on_left = s.faces.left_px >= s.faces.right_px
        sine = min(0.99, shade / dark * s.mm_per_px / s.depth_mm)
        xs.append(s.left_mm if on_left else s.right_mm)
        tans.append((1.0 if on_left else -1.0) * math.tan(math.asin(sine)))
    if len(xs) < 3 or float(np.ptp(xs)) < 20.0:
        raise VisionError(f"learning the end faces needs slivers seen at several x; got {len(xs)}")
    per_mm, at_zero = np.polyfit(np.asarray(xs), np.asarray(tans), 1)
    if per_mm <= 0.0:
        raise VisionError("learning the end faces: the slivers do not widen away from the camera's axis")
    return FaceModel(dark=dark, x0_mm=float(-at_zero / per_mm), distance_mm=float(1.0 / per_mm))
