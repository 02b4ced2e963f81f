"""Headless pictures of the cell: pybullet's TinyRenderer into a PNG written with zlib.

The PNG writer is the smallest that the format allows (one IHDR, one IDAT, IEND, 8-bit
RGB, filter 0 on every row), so no imaging library is needed.
"""

from __future__ import annotations

import struct
import zlib
from pathlib import Path

import numpy as np
import pybullet as pb

# The default camera: from the front left, above the table, looking at the work area.
CAMERA_TARGET = (0.35, -0.05, 0.75)
CAMERA_DISTANCE = 1.9
CAMERA_YAW = 50.0  # deg about world z
CAMERA_PITCH = -28.0  # deg
FIELD_OF_VIEW = 45.0  # deg, vertical


def write_png(path: Path, rgb: np.ndarray) -> Path:
    """Write an (h, w, 3) uint8 image as a PNG file."""
    h, w, _ = rgb.shape
    rows = np.hstack([np.zeros((h, 1), dtype=np.uint8), rgb.reshape(h, w * 3)])  # filter byte 0

    def chunk(kind: bytes, data: bytes) -> bytes:
        return (
            struct.pack(">I", len(data))
            + kind
            + data
            + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
        )

    header = struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)
    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(rows.tobytes(), 6))
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(png + chunk(b"IEND", b""))
    return path


def render(
    client: int,
    width: int = 800,
    height: int = 600,
    target=CAMERA_TARGET,
    distance: float = CAMERA_DISTANCE,
    yaw: float = CAMERA_YAW,
    pitch: float = CAMERA_PITCH,
) -> np.ndarray:
    """An (h, w, 3) uint8 picture of the world `client`, by the TinyRenderer (no display needed)."""
    view = pb.computeViewMatrixFromYawPitchRoll(
        list(target), distance, yaw, pitch, 0.0, 2, physicsClientId=client
    )
    proj = pb.computeProjectionMatrixFOV(FIELD_OF_VIEW, width / height, 0.05, 10.0, physicsClientId=client)
    _, _, rgba, _, _ = pb.getCameraImage(
        width,
        height,
        view,
        proj,
        renderer=pb.ER_TINY_RENDERER,
        lightDirection=[0.4, -0.6, 1.0],
        shadow=1,
        physicsClientId=client,
    )
    return np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4)[:, :, :3]


def render_png(client: int, path: Path, width: int = 800, height: int = 600, **camera) -> Path:
    return write_png(path, render(client, width, height, **camera))


def main() -> None:
    """Write the pictures of docs/workcell.md: python -m sim.snapshot [folder]."""
    import sys

    from sim.cell import CONTOUR_RISE, WORK_POSE_DEG
    from sim.puma560 import MODEL
    from sim.simcell import SimCell

    folder = Path(sys.argv[1] if len(sys.argv) > 1 else "docs/img")
    sim = SimCell()
    try:
        down = np.array([[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]])
        tip = sim.objects()["contour"][:3, 3] + np.array([0.0, 0.16, CONTOUR_RISE])
        flange = np.eye(4)
        flange[:3, :3] = down
        flange[:3, 3] = tip - down @ sim.equipped().tip[:3, 3]
        q = MODEL.solve(flange, np.radians(WORK_POSE_DEG)).q
        assert q is not None  # the contour is within reach (tests/test_sim_cell.py)
        sim.reset_joints(q)
        sim.step(0.1)
        print(sim.snapshot(folder / "workcell.png", 960, 720))  # the held tool's picture placed too
        close = render(
            sim.client, 800, 600, target=tuple(tip + [0.0, 0.0, 0.08]), distance=0.45, yaw=70, pitch=-15
        )
        print(write_png(folder / "gripper.png", close))
    finally:
        sim.close()


if __name__ == "__main__":
    main()
