"""Benchmarks built from ScanNet ground truth and synthetic buildings: query generators and their metrics.

- ``ovsg.benchmarks.emulated``: the paper's ScanNet protocol, emulated. Val (or train)
  scans are composed into multi-room buildings, agents are placed on free floor and given
  abstract relations by a seeded process, and queries (object-only and whole) are drawn
  with the geometric rules of ``ovsg.spatial.rules`` (never with a scorer under test),
  each with its query graph, English renderings and the answer's node id.
- ``ovsg.benchmarks.synthetic``: floors of furnished rooms (one storey or many) and rule-drawn
  queries, the scenes ``ovsg bench`` times from 100 to 100,000 objects.
- ``ovsg.benchmarks.metrics``: IoU_BB, IoU_3D, grounding success at IoU thresholds,
  top-1 and top-3, averaged per query and reported per query kind.

``ovsg eval emulated`` (``ovsg.evaluation.emulated``) runs the grounding methods on them;
a learned scorer trains on the same generator pointed at the train split.
"""

from __future__ import annotations
