"""English number and articles of object names, for telling labels apart and for rendering."""

from __future__ import annotations


def concept(label: str) -> str:
    """A label up to number, so that "book" and "books" never anchor each other."""
    words = label.lower().split()
    if is_plural(words[-1]):
        words[-1] = words[-1][:-2] if words[-1].endswith(("shes", "ches", "xes", "sses")) else words[-1][:-1]
    return " ".join(words)


def is_plural(name: str) -> bool:
    """A rough English plural test, for "that is" / "that are" ("the kitchen cabinets that are ...")."""
    last = name.split()[-1]
    return last.endswith("s") and not last.endswith(("ss", "us", "is"))


def article(word: str) -> str:
    """ "a" or "an" before ``word``."""
    return "an" if word[:1].lower() in "aeiou" else "a"
