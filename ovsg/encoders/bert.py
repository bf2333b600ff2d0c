"""A BERT sentence encoder in plain torch: the forward pass of a sentence-transformers BERT folder.

Why not ``sentence_transformers.SentenceTransformer``: importing it (and ``transformers``
behind it) takes about 4 s, twice everything else a cold ``ovsg ground`` does; this file
imports torch, ``tokenizers`` and ``safetensors`` only. It reads a sentence-transformers
folder made of a BERT ``Transformer``, mean ``Pooling`` and ``Normalize`` (all-MiniLM-L6-v2
is one) and gives the same vectors (checked against sentence-transformers in
``tests/ovsg/encoders/test_bert.py``); any other folder is refused with what it is.

Reads top to bottom: the config, embeddings, one encoder layer, the model, the folder loader.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import torch
import torch.nn.functional as F
from torch import Tensor, nn

#: The sentence-transformers module chain this file implements.
MODULE_CHAIN = (
    "sentence_transformers.models.Transformer",
    "sentence_transformers.models.Pooling",
    "sentence_transformers.models.Normalize",
)


@dataclass(frozen=True)
class BertConfig:
    """The fields of a Hugging Face BERT ``config.json`` that the forward pass uses."""

    vocab_size: int
    hidden_size: int
    num_hidden_layers: int
    num_attention_heads: int
    intermediate_size: int
    max_position_embeddings: int
    type_vocab_size: int
    layer_norm_eps: float

    @classmethod
    def from_json(cls, path: Path) -> BertConfig:
        doc = json.loads(path.read_text(encoding="utf-8"))
        kind = (doc.get("model_type"), doc.get("hidden_act"), doc.get("position_embedding_type", "absolute"))
        if kind != ("bert", "gelu", "absolute"):
            raise ValueError(
                f"{path}: model_type/hidden_act/position_embedding_type {kind}, this encoder reads BERT only"
            )
        return cls(**{name: doc[name] for name in cls.__dataclass_fields__})


class Embeddings(nn.Module):
    """Word + position + token-type (all type 0) embeddings, then LayerNorm."""

    def __init__(self, config: BertConfig) -> None:
        super().__init__()
        self.word_embeddings = nn.Embedding(config.vocab_size, config.hidden_size)
        self.position_embeddings = nn.Embedding(config.max_position_embeddings, config.hidden_size)
        self.token_type_embeddings = nn.Embedding(config.type_vocab_size, config.hidden_size)
        self.LayerNorm = nn.LayerNorm(config.hidden_size, eps=config.layer_norm_eps)

    def forward(self, ids: Tensor) -> Tensor:
        """Shapes: ids: (B, T) -> (B, T, H)"""
        positions = torch.arange(ids.shape[1], device=ids.device)
        x = self.word_embeddings(ids) + self.token_type_embeddings.weight[0]  # the order transformers adds them in
        return self.LayerNorm(x + self.position_embeddings(positions))


class SelfAttention(nn.Module):
    def __init__(self, config: BertConfig) -> None:
        super().__init__()
        self.heads = config.num_attention_heads
        self.query = nn.Linear(config.hidden_size, config.hidden_size)
        self.key = nn.Linear(config.hidden_size, config.hidden_size)
        self.value = nn.Linear(config.hidden_size, config.hidden_size)

    def forward(self, x: Tensor, keep: Tensor) -> Tensor:
        """Shapes: x: (B, T, H), keep: (B, 1, 1, T) bool (False at padding) -> (B, T, H)"""
        b, t, h = x.shape

        def split(y: Tensor) -> Tensor:
            return y.view(b, t, self.heads, h // self.heads).transpose(1, 2)  # (B, nh, T, hs)

        q, k, v = split(self.query(x)), split(self.key(x)), split(self.value(x))
        y = F.scaled_dot_product_attention(
            q, k, v, attn_mask=keep, scale=1 / math.sqrt(h // self.heads)
        )  # (B, nh, T, hs)
        return y.transpose(1, 2).reshape(b, t, h)


class DenseNorm(nn.Module):
    """``LayerNorm(dense(x) + residual)``: how each BERT sub-layer ends."""

    def __init__(self, inputs: int, config: BertConfig) -> None:
        super().__init__()
        self.dense = nn.Linear(inputs, config.hidden_size)
        self.LayerNorm = nn.LayerNorm(config.hidden_size, eps=config.layer_norm_eps)

    def forward(self, x: Tensor, residual: Tensor) -> Tensor:
        return self.LayerNorm(self.dense(x) + residual)


class Attention(nn.Module):
    def __init__(self, config: BertConfig) -> None:
        super().__init__()
        self.self = SelfAttention(config)
        self.output = DenseNorm(config.hidden_size, config)

    def forward(self, x: Tensor, keep: Tensor) -> Tensor:
        return self.output(self.self(x, keep), x)


class Intermediate(nn.Module):
    def __init__(self, config: BertConfig) -> None:
        super().__init__()
        self.dense = nn.Linear(config.hidden_size, config.intermediate_size)

    def forward(self, x: Tensor) -> Tensor:
        return F.gelu(self.dense(x))


class Layer(nn.Module):
    """Self-attention then the feed-forward block, each closed by a residual LayerNorm."""

    def __init__(self, config: BertConfig) -> None:
        super().__init__()
        self.attention = Attention(config)
        self.intermediate = Intermediate(config)
        self.output = DenseNorm(config.intermediate_size, config)

    def forward(self, x: Tensor, keep: Tensor) -> Tensor:
        """Shapes: x: (B, T, H) -> (B, T, H)"""
        a = self.attention(x, keep)
        return self.output(self.intermediate(a), a)


class Encoder(nn.Module):
    def __init__(self, config: BertConfig) -> None:
        super().__init__()
        self.layer = nn.ModuleList(Layer(config) for _ in range(config.num_hidden_layers))


class BertSentenceModel(nn.Module):
    """BERT, mean-pooled over the real tokens and scaled to unit norm. Parameter names are BERT's."""

    def __init__(self, config: BertConfig) -> None:
        super().__init__()
        self.config = config
        self.embeddings = Embeddings(config)
        self.encoder = Encoder(config)

    def forward(self, ids: Tensor, mask: Tensor) -> Tensor:
        """Shapes: ids: (B, T) token ids, mask: (B, T) 1 for real tokens -> (B, H) unit rows"""
        x = self.embeddings(ids)  # (B, T, H)
        keep = mask.bool()[:, None, None, :]  # (B, 1, 1, T)
        for layer in self.encoder.layer:
            x = layer(x, keep)
        weights = mask.to(x.dtype).unsqueeze(-1)  # (B, T, 1)
        pooled = (x * weights).sum(dim=1) / weights.sum(dim=1).clamp(min=1e-9)  # (B, H)
        return F.normalize(pooled, p=2, dim=1)


def check_folder(path: Path) -> int:
    """Refuse a sentence-transformers folder this file does not implement; returns its max_seq_length."""
    modules = json.loads((path / "modules.json").read_text(encoding="utf-8"))
    chain = tuple(m.get("type") for m in modules)
    if chain != MODULE_CHAIN:
        raise ValueError(f"{path}: modules {chain}; this encoder reads {MODULE_CHAIN}")
    pooling_dir = next(m["path"] for m in modules if m["type"].endswith("Pooling"))
    pooling = json.loads((path / pooling_dir / "config.json").read_text(encoding="utf-8"))
    modes = sorted(k for k, v in pooling.items() if k.startswith("pooling_mode") and v)
    if modes != ["pooling_mode_mean_tokens"]:
        raise ValueError(f"{path}: pooling {modes}; this encoder reads mean pooling only")
    return int(json.loads((path / "sentence_bert_config.json").read_text(encoding="utf-8"))["max_seq_length"])


def load_bert_sentence_model(path: Path) -> tuple[BertSentenceModel, int]:
    """The model of a sentence-transformers BERT folder (weights loaded strictly) and its max_seq_length."""
    from safetensors.torch import load_file

    max_length = check_folder(path)
    model = BertSentenceModel(BertConfig.from_json(path / "config.json"))
    state = load_file(str(path / "model.safetensors"))
    unused = {"embeddings.position_ids", "pooler.dense.weight", "pooler.dense.bias"}  # not used by mean pooling
    model.load_state_dict({k: v for k, v in state.items() if k not in unused}, strict=True)
    return model.eval(), max_length
