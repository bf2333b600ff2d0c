"""How an error message or warning quotes what the user gave: never more than a line's worth of it.

A 20,000-character query or a 1 MB label must not come back whole in a one-line error; the
message says what is wrong and shows enough of the input to find it.
"""

from __future__ import annotations

#: Characters of user input an error message or warning quotes at most.
QUOTE_LIMIT = 80


def excerpt(value: object, limit: int = QUOTE_LIMIT) -> str:
    """``repr(value)`` cut to ``limit`` characters, saying how long the whole is when it is cut."""
    shown = repr(value)
    if len(shown) <= limit:
        return shown
    size = f"{len(value):,} characters" if isinstance(value, str) else f"{len(shown):,} characters written out"
    return f"{shown[: limit - 3]}... ({size})"
