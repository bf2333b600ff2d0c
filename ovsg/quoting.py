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


def clip(text: str, limit: int = 2 * QUOTE_LIMIT) -> str:
    """``text`` on one line (line breaks and tabs as spaces), cut to ``limit`` characters: for composed lists."""
    flat = " ".join(text.split())
    return flat if len(flat) <= limit else flat[: limit - 3] + "..."
