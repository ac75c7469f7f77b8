"""The one error the project layer raises for a bad file or a bad edit."""
from __future__ import annotations

from pathlib import Path


class ProjectError(ValueError):
    """A project file or an edit that breaks the schema: names the file (when there is one) and the field.

    ``str(error)`` reads ``<file>: <field>: <reason>``, e.g.
    ``project.json: action_models[2].no_return: expected a number in [0, 1], found "abc"``.
    """

    def __init__(self, reason: str, *, field: str = "", file: str | Path | None = None) -> None:
        self.reason = _printable(reason)
        self.field = _printable(field)
        self.file = None if file is None else str(file)
        super().__init__(": ".join(part for part in (self.file, self.field, self.reason) if part))

    def in_file(self, file: str | Path) -> ProjectError:
        """The same error, told about the file it came from."""
        return ProjectError(self.reason, field=self.field, file=file)


def _printable(text: str) -> str:
    """``text`` with lone surrogates (from a file's "\\ud800") escaped, so the message can be printed."""
    return text.encode("utf-8", "backslashreplace").decode("utf-8")


class UnrecordedEdit(UserWarning):
    """The document changed outside a command, so undo cannot take it back and the window does not
    know it is modified: a bug in whatever wrote it (tests turn this warning into an error)."""
