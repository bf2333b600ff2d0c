"""The README's bad-input table is what the commands say today (``python tests/bad_inputs.py --write`` renews it).

The script runs in a fresh process, as a user's commands do: no cache or logger setting of other tests.
"""

from __future__ import annotations

import subprocess
import sys

from tests.bad_inputs import README, ROOT, readme_table


def test_the_readme_bad_input_table_is_current():
    made = subprocess.run(
        [sys.executable, str(ROOT / "tests" / "bad_inputs.py")], capture_output=True, text=True, check=True, timeout=600
    ).stdout.strip()
    assert readme_table(README.read_text(encoding="utf-8")) == made, "run: python tests/bad_inputs.py --write"
