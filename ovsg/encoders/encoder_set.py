"""Which encoder serves which role: object labels, agent/region names, relation words, instance features."""

from __future__ import annotations

from dataclasses import dataclass, field

from ovsg.encoders.base import ENCODERS, ImageTextEncoder, TextEncoder, create_encoder
from ovsg.graph.types import node_type, relation_type


@dataclass(frozen=True)
class EncoderConfig:
    """Encoder names (see ``ovsg.encoders.ENCODERS``) and their string options, per role."""

    #: Object labels and query object names.
    object: str = "minilm"
    #: Agent and region names (a sentence encoder has no fixed vocabulary).
    name: str = "minilm"
    #: Abstract relation text (GloVe separates "like" from "dislike").
    words: str = "glove"
    #: Query names read against the scene's instance features (CLIP-aligned, from the scan): the text tower
    #: of the image-text model that made them ("clip"), or None to match every node by its label.
    feature: str | None = None
    object_options: dict[str, str] = field(default_factory=dict)
    name_options: dict[str, str] = field(default_factory=dict)
    words_options: dict[str, str] = field(default_factory=dict)
    feature_options: dict[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.feature is not None and not issubclass(ENCODERS.get(self.feature), ImageTextEncoder):
            raise ValueError(
                f"EncoderConfig.feature: encoder {self.feature!r} is a text-only encoder and cannot read instance "
                "features; use the text tower of the image-text model that made them ('clip')"
            )


@dataclass(frozen=True)
class EncoderSet:
    """The encoders a scene graph and its queries must share."""

    object: TextEncoder
    name: TextEncoder
    words: TextEncoder
    #: Reads query names against instance features (``EncoderConfig.feature``); None: labels only.
    feature: TextEncoder | None = None

    @classmethod
    def from_config(cls, config: EncoderConfig | None = None) -> EncoderSet:
        config = config or EncoderConfig()
        return cls(
            object=create_encoder(config.object, **config.object_options),
            name=create_encoder(config.name, **config.name_options),
            words=create_encoder(config.words, **config.words_options),
            feature=None if config.feature is None else create_encoder(config.feature, **config.feature_options),
        )

    def for_node_type(self, type_name: str) -> TextEncoder:
        return self.object if node_type(type_name).encoder == "object" else self.name

    def for_relation_type(self, type_name: str) -> TextEncoder:
        role = relation_type(type_name).encoder
        if role != "words":
            raise ValueError(f"relation type {type_name!r} is scored from poses, not encoded as text")
        return self.words

    def for_instance_features(self) -> TextEncoder | None:
        return self.feature

    def describe(self) -> dict[str, str]:
        roles = {"object": self.object.encoder_id, "name": self.name.encoder_id, "words": self.words.encoder_id}
        return roles if self.feature is None else {**roles, "feature": self.feature.encoder_id}
