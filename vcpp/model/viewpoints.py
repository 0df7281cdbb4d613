"""Viewpoints: camera centres and camera-to-world rotations (OpenCV axes)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

WORLD_UP = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True, kw_only=True, eq=False)
class Viewpoints:
    """n camera poses.

    positions_m : (n, 3) float     camera centres, local ENU
    rotations   : (n, 3, 3) float  camera-to-world; columns are the camera's x (right), y (down),
                                   z (optical axis) in world coordinates
    """

    positions_m: np.ndarray
    rotations: np.ndarray

    def __post_init__(self) -> None:
        n = len(self.positions_m)
        if self.positions_m.shape != (n, 3) or self.rotations.shape != (n, 3, 3):
            raise ValueError("Viewpoints need (n,3) positions and (n,3,3) rotations")

    def __len__(self) -> int:
        return len(self.positions_m)

    @property
    def directions(self) -> np.ndarray:
        """(n, 3) unit optical axes in world coordinates."""
        return self.rotations[:, :, 2]

    def subset(self, index: np.ndarray) -> "Viewpoints":
        """The viewpoints at ``index`` (int indices or a bool mask), in that order."""
        index = np.asarray(index)
        return Viewpoints(positions_m=self.positions_m[index], rotations=self.rotations[index])

    @staticmethod
    def empty() -> "Viewpoints":
        """No viewpoints."""
        return Viewpoints(positions_m=np.zeros((0, 3)), rotations=np.zeros((0, 3, 3)))

    @staticmethod
    def concat(parts: "list[Viewpoints]") -> "Viewpoints":
        """The viewpoints of ``parts`` one after another."""
        if not parts:
            return Viewpoints.empty()
        return Viewpoints(
            positions_m=np.concatenate([p.positions_m for p in parts]),
            rotations=np.concatenate([p.rotations for p in parts]),
        )

    @staticmethod
    def looking(positions_m: np.ndarray, directions: np.ndarray) -> "Viewpoints":
        """Cameras at ``positions_m`` looking along ``directions``, image up as close to world up
        as the direction allows (no roll); straight up/down views get north as image up."""
        positions_m = np.asarray(positions_m, float).reshape(-1, 3)
        return Viewpoints(positions_m=positions_m, rotations=rotations_looking(directions))


def rotations_looking(directions: np.ndarray) -> np.ndarray:
    """(n, 3, 3) camera-to-world rotations with z along ``directions`` and no roll."""
    z = np.asarray(directions, float).reshape(-1, 3)
    z = z / np.linalg.norm(z, axis=1, keepdims=True)
    x = np.cross(z, WORLD_UP)  # camera right = forward x up
    small = np.linalg.norm(x, axis=1) < 1e-9
    if np.any(small):
        x[small] = np.cross(z[small], np.array([0.0, 1.0, 0.0]))
    x /= np.linalg.norm(x, axis=1, keepdims=True)
    y = np.cross(z, x)  # camera down
    return np.stack([x, y, z], axis=2)
