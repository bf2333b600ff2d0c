"""A ScanNet reconstruction's vertices (``*_vh_clean_2.ply``) and its axis alignment (``<scan>.txt``).

OVIR-3D and raw ScanNet both index points of this mesh; their boxes are read in the aligned frame
(floor at z = 0, walls along the axes), as ScanRefer's writer and OVSG's reader align them, so the
boxes agree with ScanNet's ground truth and ScanRefer's ``*_aligned_bbox.npy``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ovsg.scenes.scene_file import SceneFileError


@dataclass(frozen=True)
class ScanPoints:
    """Shapes: xyz (N, 3) metres, aligned where the scan has an alignment; rgb (N, 3) 0-255 or None."""

    xyz: np.ndarray
    rgb: np.ndarray | None


def read_scan(ply: Path) -> ScanPoints:
    """The mesh's vertices, aligned by the ``axisAlignment`` of ``<scan>.txt`` beside it when there is one."""
    xyz, rgb = read_vertices(ply)
    matrix = axis_alignment(ply.parent / f"{scan_id(ply)}.txt")
    if matrix is not None:
        xyz = xyz @ matrix[:3, :3].T + matrix[:3, 3]
    return ScanPoints(xyz, rgb)


def scan_id(ply: Path) -> str:
    """``scene0000_00`` for ``scene0000_00_vh_clean_2.ply``."""
    return ply.name.removesuffix(".ply").removesuffix("_vh_clean_2")


def read_vertices(ply: Path) -> tuple[np.ndarray, np.ndarray | None]:
    """x, y, z (N, 3) and red, green, blue (N, 3) of the PLY's vertex element (rgb None when it has none)."""
    try:
        from plyfile import PlyData, PlyParseError
    except ImportError:
        raise ValueError("reading a PLY scan needs the 'inputs' extra (plyfile): pip install 'ovsg[inputs]'") from None
    if not ply.is_file():
        raise FileNotFoundError(f"scan mesh {str(ply)!r} does not exist")
    try:
        vertex = PlyData.read(str(ply))["vertex"]
    except (PlyParseError, KeyError, ValueError, EOFError, OSError) as err:
        raise SceneFileError(f"{ply}: not a PLY mesh with a vertex element ({type(err).__name__}: {err})") from None
    names = {p.name for p in vertex.properties}
    if not {"x", "y", "z"} <= names:
        raise SceneFileError(f"{ply}: its vertices have no x, y, z (properties: {', '.join(sorted(names))})")
    xyz = np.stack([np.asarray(vertex[a], dtype=np.float64) for a in "xyz"], axis=1)
    rgb = None
    if {"red", "green", "blue"} <= names:
        rgb = np.stack([np.asarray(vertex[c], dtype=np.float64) for c in ("red", "green", "blue")], axis=1)
    return xyz, rgb


def axis_alignment(meta: Path) -> np.ndarray | None:
    """The 4 x 4 ``axisAlignment`` of a ScanNet ``<scan>.txt``, or None without the file or the line (test scans)."""
    if not meta.is_file():
        return None
    for line in meta.read_text(encoding="utf-8", errors="replace").splitlines():
        key, _, value = line.partition("=")
        if key.strip() != "axisAlignment":
            continue
        try:
            matrix = np.array([float(v) for v in value.split()]).reshape(4, 4)
        except ValueError:
            raise SceneFileError(f"{meta}: axisAlignment must be 16 numbers, got {value.strip()[:80]!r}") from None
        if not np.all(np.isfinite(matrix)):
            raise SceneFileError(f"{meta}: axisAlignment has a NaN or infinite value")
        return matrix
    return None
