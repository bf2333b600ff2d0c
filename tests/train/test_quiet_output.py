"""``python train/srp.py`` prints each Lightning line once and none of its advertisements."""

from __future__ import annotations

import logging


def test_lightning_lines_once_and_no_tips(caplog):
    from lightning.pytorch.utilities.rank_zero import rank_zero_info

    from train.run import quiet_lightning

    quiet_lightning()
    for name in ("lightning", "lightning.pytorch", "lightning.fabric"):
        logger = logging.getLogger(name)
        assert logger.propagate and not [h for h in logger.handlers if type(h) is logging.StreamHandler]
    with caplog.at_level(logging.INFO):
        rank_zero_info("💡 Tip: For seamless cloud logging, try installing something")
        rank_zero_info("GPU available: False, used: False")
    assert [r.getMessage() for r in caplog.records] == ["GPU available: False, used: False"]
