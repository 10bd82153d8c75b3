"""The fixed 3D camera: an offscreen MuJoCo render at 320 x 240 with the 2D camera's seeded perturbations.

The camera (:class:`.scene.CameraSpec`) stands 1.5 m in front of the table, level with it, a pinhole
with a shifted principal point, so the view frames the table and the NAO much as the 2D side view
does but with real perspective (the table's front and the blocks' front faces are nearer than the
NAO), shading and occlusion (a hand behind a block is hidden by it). Each rendered image then gets
the perturbations of :class:`petri_imitation.world.camera.Camera` (illumination gradient, dark frames,
colour cast, blur, noise; the same strengths, the same seeding by ``random_state`` and frame index),
and its ``fault`` (``"frozen"``, ``"blank"``), by the 2D camera's own code
(:meth:`petri_imitation.world.camera.Camera.perturbed`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ...world.camera import Camera, Perturbations
from .physics import MujocoSim

__all__ = ["MujocoCamera", "Shot"]


@dataclass(frozen=True)
class Shot:
    """One frame: ``image`` RGB uint8 (H, W, 3), its ``index``, the world ``time_s``, the ``perturbations`` applied."""

    image: NDArray[np.uint8]
    index: int
    time_s: float
    perturbations: dict[str, float]


class MujocoCamera:
    """Renders :class:`Shot` s of a :class:`~.physics.MujocoSim` from its fixed camera ``front``.

    ``fps``: frames a second a recorder takes; ``perturb``: scales every perturbation (0 clean, 1 the full
    mix); ``random_state`` seeds them; ``fault``: ``None``, ``"frozen"`` or ``"blank"``.
    """

    def __init__(self, sim: MujocoSim, *, fps: float = 6.0, perturb: float = 0.5, random_state: int = 0,
                 perturbations: Perturbations | None = None, fault: str | None = None) -> None:
        spec = sim.spec.camera
        self.sim = sim
        self._perturber = Camera(fps=fps, perturb=perturb, random_state=random_state,  # its perturbations and fault
                                 perturbations=perturbations, fault=fault, ruler=None)
        self.fps, self.perturb, self.fault = float(fps), float(perturb), fault
        self.random_state = int(random_state)
        self._renderer = sim.mj.Renderer(sim.model, spec.height_px, spec.width_px)
        self._camera = "front"
        self._count = 0

    def render_clean(self) -> NDArray[np.uint8]:
        """The unperturbed image of the scene as it is now, RGB uint8 (H, W, 3)."""
        self._renderer.update_scene(self.sim.data, camera=self._camera)
        return np.asarray(self._renderer.render(), dtype=np.uint8).copy()

    def render(self, index: int | None = None) -> Shot:
        """Frame number ``index`` (default: the next in this camera's count) of the scene as it is now."""
        if index is None:
            index = self._count
        self._count = index + 1
        image, strengths, _ = self._perturber.perturbed(self.render_clean(), index)
        return Shot(image, int(index), self.sim.time_s, strengths)

    def close(self) -> None:
        """Free the renderer's GL context."""
        self._renderer.close()
