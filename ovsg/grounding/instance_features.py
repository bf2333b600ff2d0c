"""Query names read against CLIP-aligned instance features: what the scan saw, not only what it was labelled.

An object with a ``feature`` (OVIR-3D/ConceptGraphs: a CLIP image feature fused over its views)
is matched by the CLIP text tower's feature of the query name. Its node distance is

    d = NAME_TEMPERATURE * logit_scale * max(0, cos(f, t(label)) - cos(f, t(name)))

where ``f`` is the instance feature, ``t`` the CLIP text feature, ``label`` the object's own
label and ``logit_scale`` the model's trained temperature (100 for released CLIP weights).
Why this scale: image-text cosines of CLIP sit near 0.2-0.35 whatever matches, so ``1 - cos``
would put every object "far" on the scale of the label path (1 - cosine of two text
features, where an exact label is 0). Measured against the object's own label instead, the
label itself is 0, a name that fits the image as well or better is 0, and a name that fits
worse is as far as CLIP's own zero-shot softmax says: the scene-relative reading
(``scene_names.SceneNames.relative``) divides distances by ``NAME_TEMPERATURE``, so there
``d / NAME_TEMPERATURE`` is exactly the CLIP logit gap ``logit_scale * (cos_label - cos_name)``
between the label and the name. With CLIP's 100, a 0.05 cosine gap (a different kind of
thing) is distance 0.5, ``WEAK_MATCH_DISTANCE``.

How it combines with the other paths: for an object with a feature this distance replaces the
label's text distance (the feature is the instance's own evidence; its label is only the
reference). The scene-relative reading then treats it like any name distance: a label of the
name's own kind is still an exact match (distance 0), and the softmax over the scene's labels
normalises it. Objects without a feature keep the label path unchanged. Colour words are read
by CLIP with the name ("brown chair" against the feature), so such objects get no colour-table
term (``attributes.py``); size words stay with the boxes.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ovsg.graph.scene_graph import InstanceFeatures
from ovsg.grounding.attributes import AttributeReading
from ovsg.grounding.scene_names import NAME_TEMPERATURE
from ovsg.query.graph import QueryNode


def instance_text(node: QueryNode, reading: AttributeReading | None) -> str:
    """What CLIP reads of a query node: its name with every attribute word but the size words (boxes score those)."""
    if reading is None:
        return node.described
    spoken = set(reading.kept) | set(reading.colour_words)
    return replace(node, attributes=tuple(a for a in node.attributes if a in spoken)).described


def instance_distances(instance: InstanceFeatures, text_feature: np.ndarray) -> np.ndarray:
    """Node distance of each object with a feature to a name (module docstring).

    Shapes: text_feature (D,) unit, the instance encoder's -> (F,) aligned with ``instance.rows``.
    """
    gap = instance.label_fit - instance.features @ text_feature  # (F,)
    return NAME_TEMPERATURE * instance.logit_scale * np.maximum(gap, 0.0)
