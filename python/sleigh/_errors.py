"""The exceptions of sleigh. Every message is the Rust library's, unchanged."""

from __future__ import annotations

from typing import Any, Optional


class SpecError(ValueError):
    """A spec that cannot be read: the message names the file, line and column and says what
    to change; they are also the attributes ``file``, ``line`` and ``column`` (1-based)."""

    def __init__(self, message: str, file: str, line: int, column: int) -> None:
        super().__init__(message)
        self.file = file
        self.line = line
        self.column = column


class NumericalError(RuntimeError):
    """The numbers failed: Newton did not converge, an integration blew up or hit its step
    limit, a branch could not start. ``partial`` is the result up to the failure where there
    is one (a :class:`sleigh.Trajectory` for ``simulate``), else ``None``."""

    def __init__(self, message: str, partial: Optional[Any] = None) -> None:
        super().__init__(message)
        self.partial = partial
