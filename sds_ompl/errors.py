"""Exceptions that carry enough context to tell a user what to fix."""

import os

__all__ = ["InputError", "SceneError", "MeshWarning"]


class InputError(ValueError):
    """A user's input file (or an option about it) is invalid.

    Parameters
    ----------
    source : str
        The file the problem is in (or ``"<scene>"`` for an in-memory scene).
    field : str
        Where in the file, as a path such as ``obstacles[2].radius``;
        empty when the problem is the file as a whole.
    message : str
        What is wrong, in words.
    """

    def __init__(self, source: str | os.PathLike[str], field: str, message: str) -> None:
        self.source = str(source)
        self.field = field
        self.message = message
        where = f"{self.source}: {field}: " if field else f"{self.source}: "
        super().__init__(where + message)


class SceneError(InputError):
    """A scene file is invalid."""


class MeshWarning(UserWarning):
    """A mesh file was loaded on an assumption (an open body that looks like a solid with holes, a closed body
    wound inconsistently); the message names the file, the body and what was assumed."""
