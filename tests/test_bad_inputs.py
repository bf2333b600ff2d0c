"""The README's bad-input table is what the commands say today (``python tests/bad_inputs.py --write`` renews it)."""

from __future__ import annotations

from tests.bad_inputs import README, readme_table, table


def test_the_readme_bad_input_table_is_current(encoders):
    assert readme_table(README.read_text(encoding="utf-8")) == table(), "run: python tests/bad_inputs.py --write"
