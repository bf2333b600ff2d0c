"""Which encoder serves which role: object labels, agent/region names, relation words."""

from __future__ import annotations

from dataclasses import dataclass, field

from ovsg.encoders.base import TextEncoder, create_encoder
from ovsg.graph.types import node_type, relation_type


@dataclass(frozen=True)
class EncoderConfig:
    """Encoder names (see ``ovsg.encoders.ENCODERS``) and their string options, per role."""

    #: Object labels and query object names; must match the space of any instance features in a scene.
    object: str = "minilm"
    #: Agent and region names (a sentence encoder has no fixed vocabulary).
    name: str = "minilm"
    #: Abstract relation text (GloVe separates "like" from "dislike").
    words: str = "glove"
    object_options: dict[str, str] = field(default_factory=dict)
    name_options: dict[str, str] = field(default_factory=dict)
    words_options: dict[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class EncoderSet:
    """The three encoders a scene graph and its queries must share."""

    object: TextEncoder
    name: TextEncoder
    words: TextEncoder

    @classmethod
    def from_config(cls, config: EncoderConfig | None = None) -> EncoderSet:
        config = config or EncoderConfig()
        return cls(
            object=create_encoder(config.object, **config.object_options),
            name=create_encoder(config.name, **config.name_options),
            words=create_encoder(config.words, **config.words_options),
        )

    def for_node_type(self, type_name: str) -> TextEncoder:
        return self.object if node_type(type_name).encoder == "object" else self.name

    def for_relation_type(self, type_name: str) -> TextEncoder:
        role = relation_type(type_name).encoder
        if role != "words":
            raise ValueError(f"relation type {type_name!r} is scored from poses, not encoded as text")
        return self.words

    def describe(self) -> dict[str, str]:
        return {"object": self.object.encoder_id, "name": self.name.encoder_id, "words": self.words.encoder_id}
