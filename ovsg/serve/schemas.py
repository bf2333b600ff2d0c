"""Request bodies of the server, checked field by field before anything is parsed or grounded.

Names (method, parser, spatial scorer, ablated parts) are checked against the same registries
the command line's choices come from, so the server accepts exactly what ``ovsg ground`` does.
"""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator

from ovsg.grounding.config import ABLATABLE_PARTS, GroundingConfig
from ovsg.parsing import PARSERS
from ovsg.registry import Registry
from ovsg.scorers import SCORERS
from ovsg.session import GroundOptions
from ovsg.spatial.frames import FrameName
from ovsg.spatial.scorer import SPATIAL_SCORERS

#: Longest query text accepted (characters); the longest development-set description is ~600.
MAX_QUERY_CHARS = 2000
MAX_TOP_K = 100


def _choice(value: str, registry: Registry) -> str:
    if value not in registry.names():  # exact names, as the command line's choices
        raise ValueError(f"unknown {registry.kind} {value!r}; choose one of: {', '.join(registry.names())}")
    return value


class ParseRequest(BaseModel):
    model_config = ConfigDict(extra="forbid")

    query: str = Field(min_length=1, max_length=MAX_QUERY_CHARS, description="an English query")
    parser: str = Field("offline", description="a name in ovsg.parsing.PARSERS")
    scene: str | None = Field(None, description="a loaded scene whose agent and region names the parser reads")

    @field_validator("parser")
    @classmethod
    def _parser(cls, value: str) -> str:
        return _choice(value, PARSERS)


class GroundRequest(BaseModel):
    """The flags of ``ovsg ground`` as fields; the answer is what ``ovsg ground --json`` prints."""

    model_config = ConfigDict(extra="forbid")

    scene: str = Field(description="a loaded scene's name (GET /scenes)")
    query: str = Field(min_length=1, max_length=MAX_QUERY_CHARS, description="English, or DSL with 'target @'")
    method: str = Field(GroundingConfig.method, description="a name in ovsg.SCORERS")
    top_k: int = Field(GroundingConfig.top_k, ge=1, le=MAX_TOP_K)
    parser: str = Field("offline", description="a name in ovsg.parsing.PARSERS")
    spatial_scorer: str = Field(GroundingConfig.spatial_scorer, description="a name in ovsg.SPATIAL_SCORERS")
    frame: FrameName = GroundingConfig.frame
    dsl: bool | None = Field(None, description="true: DSL, false: English, null: DSL when it has 'target @'")
    ablate: list[Literal[ABLATABLE_PARTS]] = Field(default_factory=list)  # type: ignore[valid-type]

    @field_validator("method")
    @classmethod
    def _method(cls, value: str) -> str:
        return _choice(value, SCORERS)

    @field_validator("parser")
    @classmethod
    def _parser(cls, value: str) -> str:
        return _choice(value, PARSERS)

    @field_validator("spatial_scorer")
    @classmethod
    def _spatial(cls, value: str) -> str:
        return _choice(value, SPATIAL_SCORERS)

    def options(self) -> GroundOptions:
        return GroundOptions(
            method=self.method,
            top_k=self.top_k,
            parser=self.parser,
            spatial_scorer=self.spatial_scorer,
            frame=self.frame,
            dsl=self.dsl,
            ablate=tuple(self.ablate),
        )


class ViewRequest(GroundRequest):
    """A ``/ground`` request plus which of the ranked results the viewer details (0: the best)."""

    selected: int = Field(0, ge=0, lt=MAX_TOP_K)
