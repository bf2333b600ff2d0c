"""Attribute words of a query node scored against the scene: colour in CIELAB, size and shape from the boxes.

A query node's attributes ("box (brown, large)") are read with the tables of
``ovsg/data/attribute_words.json``. Every term compares the node's peers, the
scene nodes that already match its name (the target's candidates, an anchor's
pool): "the brown box" is the brownest of the boxes, "the large box" the largest.
Each term is ``weight * (x - best) / max(spread, floor)``, where ``x`` is how far a
peer is from the word (a colour difference, or minus the log of a box measure),
``best`` the nearest peer's and ``spread`` the peers' range: 0 for the best peer,
``weight`` for the worst, whatever the scene's scale. Mean colours of ScanNet scans
are dark and desaturated, so absolute distances to a named colour would be read
against a drifting baseline; only the order among peers matters here. Words the
tables do not know stay in the name text, as before.

An object without a colour gets no colour term and reads its colour words with its
name (``AttributeReading.colour_words``). An object with a CLIP-aligned instance feature
that an instance encoder reads gets no colour term either: CLIP reads "brown box"
against its feature (``instance_features.py``), which sees the object's colour better
than a mean of point colours does; this table is what works without one.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Literal, TypedDict

import numpy as np

from ovsg.graph.box import largest_face
from ovsg.word_tables import WordTables

Measure = Literal["size", "height", "length", "breadth"]


class _Shade(TypedDict):
    lightness: int
    chroma: int


class _Size(TypedDict):
    measure: Measure
    sign: Literal[1, -1]


_TABLES = WordTables.packaged("attribute_words")
#: sRGB (0-255) of each colour name.
COLOURS: dict[str, list[int]] = _TABLES.take("colours", dict[str, list[int]])
#: Other spellings of a colour name.
COLOUR_ALIASES: dict[str, str] = _TABLES.take("colour_aliases", dict[str, str])
#: Words that shift the colour after them ("light brown").
SHADES: dict[str, _Shade] = _TABLES.take("shades", dict[str, _Shade])
#: Size and shape words and the box measure each prefers.
SIZES: dict[str, _Size] = _TABLES.take("sizes", dict[str, _Size])
_TABLES.close()

#: Weight of the colour term (nats between the best and the worst peer).
COLOUR_WEIGHT = 2.0
#: Colour differences (CIE76 delta E) below this are not told apart: peers this close get nearly the same term.
COLOUR_FLOOR = 10.0
#: Weight of each size or shape term. Boxes measure size far better than mean point colours measure
#: colour, so a size word weighs more than a colour word. On the development sets (at adf7952), 1.5 / 2
#: / 3 / 4 / 6 / 10: Nr3D 71.68 / 71.78 / 71.89 / 72.11 / 72.22 / 72.00, ScanRefer 69.7 / 69.8 / 69.9 /
#: 69.9 / 70.0 / 69.9 (colour at 3 with size at 6: 72.11 / 69.2).
SIZE_WEIGHT = 6.0
#: Box measures within this ratio are not told apart (log units).
SIZE_FLOOR = float(np.log(1.25))
#: Peers whose attribute term is within this of the best fit the words as well ("facing the white doors").
SAME_ATTRIBUTE = 0.5
#: A neutral grey for a shade named alone ("the dark one").
_NEUTRAL = (128, 128, 128)


def srgb_to_lab(rgb: np.ndarray) -> np.ndarray:
    """CIELAB (D65) of sRGB colours on the 0-255 scale. Shapes: (..., 3) -> (..., 3) L*, a*, b*."""
    c = np.asarray(rgb, dtype=np.float64) / 255.0
    linear = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    to_xyz = np.array(
        [[0.4124564, 0.3575761, 0.1804375], [0.2126729, 0.7151522, 0.0721750], [0.0193339, 0.1191920, 0.9503041]]
    )
    xyz = linear @ to_xyz.T / np.array([0.95047, 1.0, 1.08883])  # relative to the D65 white
    f = np.where(xyz > (6 / 29) ** 3, np.cbrt(xyz), xyz / (3 * (6 / 29) ** 2) + 4 / 29)
    return np.stack([116 * f[..., 1] - 16, 500 * (f[..., 0] - f[..., 1]), 200 * (f[..., 1] - f[..., 2])], axis=-1)


def colour_of(word: str) -> np.ndarray | None:
    """CIELAB (3,) of a colour attribute ("brown", "light brown", "dark"), or None if the tables do not know it."""
    words = word.split()
    shades, name = words[:-1], COLOUR_ALIASES.get(words[-1], words[-1])
    if name in SHADES and not shades:  # a shade alone
        shades, rgb = [name], _NEUTRAL
    elif name in COLOURS and all(s in SHADES for s in shades):
        rgb = tuple(COLOURS[name])
    else:
        return None
    lab = srgb_to_lab(np.asarray(rgb))
    for shade in shades:
        lab = np.array(
            [
                np.clip(lab[0] + SHADES[shade]["lightness"], 0.0, 100.0),
                *(lab[1:] * SHADES[shade]["chroma"] / 100.0),
            ]
        )
    return lab


@dataclass(frozen=True)
class AttributeReading:
    """What the tables make of a node's attributes.

    ``colour``: the CIELAB colour (3,) its colour words name together (None without
    colour words); ``sizes``: (measure, sign) of each size word; ``colour_words`` and
    ``kept``: the colour words, and the words no table reads (read with the name).
    """

    colour: np.ndarray | None
    sizes: tuple[tuple[Measure, int], ...]
    colour_words: tuple[str, ...]
    kept: tuple[str, ...]

    @property
    def scores_anything(self) -> bool:
        return self.colour is not None or bool(self.sizes)


@lru_cache(maxsize=1024)
def read_attributes(attributes: tuple[str, ...]) -> AttributeReading:
    """Split a node's attributes into colour, size and the rest; several colours are their mean ("white and blue")."""
    colours, sizes, colour_words, kept = [], [], [], []
    for word in attributes:
        lab = colour_of(word)
        if lab is not None:
            colours.append(lab)
            colour_words.append(word)
        elif word in SIZES:
            sizes.append((SIZES[word]["measure"], SIZES[word]["sign"]))
        else:
            kept.append(word)
    # a mean point colour mixes the colours of the parts (averaged here in CIELAB)
    colour = np.mean(colours, axis=0) if colours else None
    return AttributeReading(colour, tuple(sizes), tuple(colour_words), tuple(kept))


def attribute_distances(reading: AttributeReading, boxes: np.ndarray, colours: np.ndarray) -> np.ndarray:
    """The attribute term of each peer (0 for the best), summed over the node's colour and size words.

    Shapes: boxes (M, 6) min xyz, max xyz; colours (M, 3) sRGB 0-255, NaN where unknown -> (M,).
    A peer without a colour gets no colour term; with fewer than two peers to compare, no term at all.
    """
    out = np.zeros(len(boxes))
    if len(boxes) < 2:
        return out
    if reading.colour is not None:
        known = np.all(np.isfinite(colours), axis=1)
        if known.sum() >= 2:
            delta_e = np.linalg.norm(srgb_to_lab(colours[known]) - reading.colour, axis=1)
            out[known] += _relative(delta_e, COLOUR_FLOOR, COLOUR_WEIGHT)
    for measure, sign in reading.sizes:
        out += _relative(-sign * np.log(_measure(boxes, measure)), SIZE_FLOOR, SIZE_WEIGHT)
    return out


def _measure(boxes: np.ndarray, measure: Measure) -> np.ndarray:
    """A box measure. Shapes: (M, 6) -> (M,)."""
    if measure == "size":
        return largest_face(boxes)
    sizes = np.maximum(boxes[:, 3:] - boxes[:, :3], 1e-6)  # (M, 3)
    if measure == "height":
        return sizes[:, 2]
    footprint = np.sort(sizes[:, :2], axis=1)
    return footprint[:, 1] if measure == "length" else footprint[:, 0]


def _relative(badness: np.ndarray, floor: float, weight: float) -> np.ndarray:
    """``weight * (x - best) / max(spread, floor)``. Shapes: (M,) -> (M,)."""
    gap = badness - badness.min()
    return weight * gap / max(float(gap.max()), floor)
