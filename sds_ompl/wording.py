"""How the command line, the summaries and the messages say a count (``1 obstacle``, ``2 obstacles``) and a vector
(``[326.363, 0, 417.355]``)."""

from collections.abc import Iterable

__all__ = ["counted", "vector_text"]

#: Plurals that are not the word and an ``s``.
IRREGULAR_PLURALS = {"box": "boxes", "mesh": "meshes", "body": "bodies", "convex": "convex"}


def counted(count: int, noun: str) -> str:
    """str: ``count`` and ``noun``, the noun plural unless the count is one (``1 box``, ``3 boxes``, ``0 meshes``)."""
    if count == 1:
        return f"{count} {noun}"
    words = noun.split(" ")
    words[-1] = IRREGULAR_PLURALS.get(words[-1], words[-1] + "s")
    return f"{count} {' '.join(words)}"


def vector_text(values: Iterable[float], digits: int = 6) -> str:
    """str: a vector as every message prints one, ``[326.363, 0, 417.355]`` (``digits`` significant digits)."""
    return "[" + ", ".join(f"{float(value):.{digits}g}" for value in values) + "]"
