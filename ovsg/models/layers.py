"""Building blocks shared by the architectures in ``ovsg/models``."""

from __future__ import annotations

from torch import Tensor, nn


class MLP(nn.Module):
    """``layers`` linear layers with GELU between them (none after the last)."""

    def __init__(self, d_in: int, d_hidden: int, d_out: int, layers: int, dropout: float = 0.0) -> None:
        super().__init__()
        dims = [d_in] + [d_hidden] * (layers - 1) + [d_out]
        blocks: list[nn.Module] = []
        for i in range(layers):
            blocks.append(nn.Linear(dims[i], dims[i + 1]))
            if i < layers - 1:
                blocks.append(nn.GELU())
                if dropout > 0:
                    blocks.append(nn.Dropout(dropout))
        self.net = nn.Sequential(*blocks)

    def forward(self, x: Tensor) -> Tensor:
        """Shapes: x: (..., d_in) -> (..., d_out)"""
        return self.net(x)
