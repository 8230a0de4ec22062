"""Errors that are the user's to fix: the CLI prints the message and exits 2.

Anything else that escapes is a bug and keeps its traceback.
"""

from __future__ import annotations


class UserError(Exception):
    """Bad input (a file, a key, a value, a command line) with a message that says where."""

    exit_code = 2

    def __init__(self, message: str, *, source: str = "", where: str = "") -> None:
        self.source = source
        self.where = where
        prefix = source
        if where:
            prefix = f"{source}: {where}" if source else where
        super().__init__(_one_line(f"{prefix}: {message}" if prefix else message))


def _one_line(text: str) -> str:
    """The message as one line: a newline or other control character (from the input) as its escape."""
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


class ConfigError(UserError):
    """A config file or --set override that does not match the schema."""


class WorldError(UserError):
    """A world file that cannot be loaded or is not a usable maze."""


class MapFileError(UserError):
    """A saved map (YAML + PGM) that is unreadable, corrupt or made for another grid."""
