"""Small outputs of each tool, written the way the tool writes them (same containers, keys, dtypes, file names).

- ConceptGraphs: ``utils/general_utils.py`` ``save_pointcloud`` gzip-pickles a dict whose ``objects`` is
  ``MapObjectList.to_serializable()`` of ``slam/slam_classes.py``.
- OVIR-3D: ``src/proposed_fusion.py`` pickles a networkx DiGraph built by ``build_scene_graph`` into
  ``<scan>/detic_output/<exp>/predictions/``, beside ``<scan>/<scan>_vh_clean_2.ply`` and ``<scan>.txt``.
- ScanRefer: ``data/scannet/load_scannet_data.py`` ``np.save``s the (N, 8) aligned boxes.
- ScanNet: a scan folder with a binary PLY mesh (x, y, z float; red, green, blue, alpha uchar; faces),
  ``segIndices`` JSON, ``segGroups`` aggregation JSON and the ``axisAlignment`` line of ``<scan>.txt``.
"""

from __future__ import annotations

import gzip
import json
import pickle
import uuid
from dataclasses import dataclass
from pathlib import Path

import numpy as np

SCAN = "scene0999_00"
#: A 90-degree turn about z plus a shift, as ScanNet's axisAlignment lines read (row-major 4 x 4).
ALIGNMENT = np.array([[0.0, -1.0, 0.0, 1.0], [1.0, 0.0, 0.0, 2.0], [0.0, 0.0, 1.0, 0.5], [0.0, 0.0, 0.0, 1.0]])


@dataclass(frozen=True)
class SampleObject:
    label: str
    points: np.ndarray  # (P, 3)
    colors: np.ndarray  # (P, 3) in 0-1
    feature: np.ndarray  # (D,)


def sample_objects(rng: np.random.Generator, dim: int = 16) -> list[SampleObject]:
    """A table with a mug on it and a chair beside it, as point clouds with colours and unit features."""
    specs = [("table", [0.0, 0.0, 0.0], [1.2, 0.8, 0.75]), ("mug", [0.5, 0.3, 0.75], [0.6, 0.4, 0.85])]
    specs.append(("chair", [1.5, 0.0, 0.0], [2.0, 0.5, 0.9]))
    objects = []
    for label, lo, hi in specs:
        points = rng.uniform(lo, hi, size=(40, 3))
        points[0], points[1] = lo, hi  # the bounds are reached
        feature = rng.normal(size=dim).astype(np.float32)
        objects.append(
            SampleObject(label, points, rng.uniform(0.2, 0.8, size=(40, 3)), feature / np.linalg.norm(feature))
        )
    return objects


def conceptgraphs_object(obj: SampleObject, index: int, class_names: list[str]) -> dict:
    """One entry of ``to_serializable()``: the detection dict with ``pcd``/``bbox`` replaced by numpy arrays."""
    class_id = class_names.index(obj.label)
    lo, hi = obj.points.min(0), obj.points.max(0)
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    return {
        "id": uuid.uuid4(),
        "image_idx": [3, 7],
        "mask_idx": [index, index],
        "color_path": ["/data/room0/results/frame000003.jpg", "/data/room0/results/frame000007.jpg"],
        "class_name": obj.label,
        "class_id": [class_id, class_id],
        "num_detections": 2,
        "mask": [np.zeros((6, 8), dtype=bool), np.ones((6, 8), dtype=bool)],
        "xyxy": [np.array([1.0, 2.0, 5.0, 6.0], dtype=np.float32)] * 2,
        "conf": [np.float32(0.91), np.float32(0.87)],
        "n_points": len(obj.points),
        "contain_number": [None],
        "inst_color": np.array([0.2, 0.4, 0.6]),
        "is_background": False,
        "clip_ft": obj.feature,
        "text_ft": obj.feature.copy(),
        "num_obj_in_class": 1,
        "curr_obj_num": index + 1,
        "new_counter": index + 1,
        "pcd_np": obj.points,
        "bbox_np": corners,
        "pcd_color_np": obj.colors,
    }


def write_conceptgraphs_map(path: Path, objects: list[dict], class_names: list[str], **changes: object) -> Path:
    """The results dict ``save_pointcloud`` gzip-pickles (with ``changes`` to its keys, as other versions write)."""
    results = {
        "objects": objects,
        "cfg": {"dataset_root": "/data", "scene_id": "room0", "spatial_sim_type": "overlap"},
        "class_names": class_names,
        "class_colors": {str(i): [0.5, 0.5, 0.5] for i in range(len(class_names))},
        "edges": None,
        **changes,
    }
    with gzip.open(path, "wb") as f:
        pickle.dump(results, f)
    return path


def write_ply(path: Path, xyz: np.ndarray, rgb: np.ndarray) -> None:
    """A binary PLY mesh laid out as ScanNet's ``*_vh_clean_2.ply`` (vertex colours with alpha, faces)."""
    from plyfile import PlyData, PlyElement

    vertex = np.empty(
        len(xyz),
        dtype=[("x", "f4"), ("y", "f4"), ("z", "f4"), ("red", "u1"), ("green", "u1"), ("blue", "u1"), ("alpha", "u1")],
    )
    for i, axis in enumerate("xyz"):
        vertex[axis] = xyz[:, i]
    for i, channel in enumerate(("red", "green", "blue")):
        vertex[channel] = rgb[:, i]
    vertex["alpha"] = 255
    faces = np.empty(len(xyz) // 3, dtype=[("vertex_indices", "i4", (3,))])
    faces["vertex_indices"] = np.arange(len(faces) * 3).reshape(-1, 3)
    PlyData([PlyElement.describe(vertex, "vertex"), PlyElement.describe(faces, "face")], text=False).write(str(path))


def write_meta(folder: Path, scan: str = SCAN) -> None:
    """``<scan>.txt`` as ScanNet writes it: key = value lines, one of them axisAlignment."""
    lines = [
        "colorHeight = 968",
        "colorWidth = 1296",
        "axisAlignment = " + " ".join(f"{v:g}" for v in ALIGNMENT.ravel()),
    ]
    (folder / f"{scan}.txt").write_text("\n".join(lines) + "\n")


def aligned(xyz: np.ndarray) -> np.ndarray:
    """What the readers must turn raw scan coordinates into."""
    return xyz @ ALIGNMENT[:3, :3].T + ALIGNMENT[:3, 3]


def mesh_points(objects: list[SampleObject]) -> tuple[np.ndarray, np.ndarray, list[np.ndarray]]:
    """All objects' points in one mesh (float32, as the PLY stores them), colours 0-255, and each object's indices."""
    xyz = np.concatenate([o.points for o in objects]).astype(np.float32).astype(np.float64)
    rgb = np.round(np.concatenate([o.colors for o in objects]) * 255)
    starts = np.cumsum([0] + [len(o.points) for o in objects])
    return xyz, rgb, [np.arange(a, b) for a, b in zip(starts[:-1], starts[1:])]


def write_ovir3d(root: Path, objects: list[SampleObject]) -> Path:
    """An OVIR-3D scan folder and its prediction pickle (a DiGraph as ``build_scene_graph`` makes it)."""
    import networkx as nx

    scan = root / SCAN
    predictions = scan / "detic_output" / "imagenet21k-0.3" / "predictions"
    predictions.mkdir(parents=True)
    xyz, rgb, indices = mesh_points(objects)
    write_ply(scan / f"{SCAN}_vh_clean_2.ply", xyz, rgb)
    write_meta(scan)
    graph = nx.DiGraph()
    graph.add_nodes_from(range(len(objects)))
    for i, (obj, idx) in enumerate(zip(objects, indices)):
        graph.nodes[i]["center"] = xyz[idx].mean(0)
        graph.nodes[i]["pt_indices"] = idx.astype(np.int32)
        graph.nodes[i]["feature"] = obj.feature.astype(np.float16)
        graph.nodes[i]["detections"] = [("0003", np.int64(i), np.int64(25 + i))]
        graph.nodes[i]["top5_vocabs"] = [obj.label, "box", "shelf", "lamp", "cup"]
    path = predictions / "proposed_fusion_detic_iou-0.25_recall-0.50_feature-0.75_interval-300.pkl"
    with open(path, "wb") as fp:
        pickle.dump(graph, fp)
    return path


def write_scannet_scan(root: Path, objects: list[SampleObject]) -> Path:
    """A raw ScanNet scan folder: each object two segments, plus one unclaimed segment of wall points."""
    scan = root / SCAN
    scan.mkdir(parents=True)
    xyz, rgb, indices = mesh_points(objects)
    wall = np.array([[3.0, 3.0, 0.0], [3.0, 3.0, 2.5], [3.1, 3.0, 1.0]])
    write_ply(
        scan / f"{SCAN}_vh_clean_2.ply", np.concatenate([xyz, wall]), np.concatenate([rgb, np.full((3, 3), 200.0)])
    )
    write_meta(scan)
    seg = np.zeros(len(xyz) + len(wall), dtype=np.int64)
    groups = []
    for i, (obj, idx) in enumerate(zip(objects, indices)):
        seg[idx] = 10 * i + 1 + (np.arange(len(idx)) % 2)  # two segments per object
        groups.append({"id": i, "objectId": i, "segments": [10 * i + 1, 10 * i + 2], "label": obj.label})
    seg[len(xyz) :] = 999
    segs = {"params": {"kThresh": "0.0001", "segMinVerts": "20"}, "sceneId": SCAN, "segIndices": seg.tolist()}
    (scan / f"{SCAN}_vh_clean_2.0.010000.segs.json").write_text(json.dumps(segs))
    aggregation = {"sceneId": f"scannet.{SCAN}", "appId": "Aggregator.v2", "segGroups": groups}
    aggregation["segmentsFile"] = f"scannet.{SCAN}_vh_clean_2.0.010000.segs.json"
    (scan / f"{SCAN}.aggregation.json").write_text(json.dumps(aggregation))
    return scan


def write_label_table(path: Path) -> Path:
    """A few rows of ScanNet's ``scannetv2-labels.combined.tsv`` (its header and columns)."""
    header = ["id", "raw_category", "category", "count", "nyu40id", "eigen13id", "nyuClass", "nyu40class"]
    rows = [
        ["2", "chair", "chair", "4646", "5", "4", "chair", "chair"],
        ["3", "table", "table", "1170", "7", "10", "table", "table"],
    ]
    rows.append(["5", "door", "door", "1400", "8", "12", "door", "door"])
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join("\t".join(r) for r in [header, *rows]) + "\n")
    return path
