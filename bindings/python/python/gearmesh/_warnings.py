"""Warnings with the codes of ``summary.json``.

:class:`RunWarning` is a ``str`` (the message, as the CLI prints it after ``warning:``) that also
carries its ``code`` (``"pinion_fit_range"``, ``"dynamics_not_steady"``, …), so code written for
plain strings keeps working and code that filters by kind can. :func:`collect` folds the warnings
of a batch into one :class:`BatchWarning` per distinct (code, message), with the number of
designs that gave it.
"""

from __future__ import annotations

from typing import Any, Iterable, List


class RunWarning(str):
    """A warning of a run: the message (this string) and its ``code``."""

    code: str

    def __new__(cls, message: str, code: str = "") -> "RunWarning":
        w = super().__new__(cls, message)
        w.code = code
        return w

    @property
    def message(self) -> str:
        return str(self)

    def __reduce__(self) -> Any:
        return (RunWarning, (str(self), self.code))

    def __repr__(self) -> str:
        return f"RunWarning(code={self.code!r}, {str(self)!r})"


class BatchWarning:
    """One distinct warning of a batch: ``code``, ``message`` and ``count`` (how many designs
    gave it) with their indices ``designs``."""

    __slots__ = ("code", "message", "designs")

    def __init__(self, code: str, message: str) -> None:
        self.code = code
        self.message = message
        self.designs: List[int] = []

    @property
    def count(self) -> int:
        return len(self.designs)

    def __repr__(self) -> str:
        return f"BatchWarning(code={self.code!r}, count={self.count}, {self.message!r})"

    def __str__(self) -> str:
        code = f"[{self.code}] " if self.code else ""
        return f"{code}{self.message} ({self.count} design{'s' if self.count != 1 else ''})"


def collect(results: Iterable[Any]) -> List[BatchWarning]:
    """The distinct warnings of ``results`` (by index; entries without ``warnings`` skipped), in
    the order they first appear."""
    seen: dict = {}
    for i, r in enumerate(results):
        for w in getattr(r, "warnings", None) or []:
            key = (getattr(w, "code", ""), str(w))
            if key not in seen:
                seen[key] = BatchWarning(*key)
            if not seen[key].designs or seen[key].designs[-1] != i:
                seen[key].designs.append(i)
    return list(seen.values())
