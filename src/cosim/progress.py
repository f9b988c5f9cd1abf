"""Progress bars, drawn on a terminal only: tqdm is imported when a bar is shown (it is not, with
--quiet or when stderr is not a terminal, as tqdm's own `disable=None` decides)."""

from __future__ import annotations

import sys
from typing import Any, Iterable


class _Silent:
    """The part of tqdm's interface cosim uses, doing nothing."""

    def __init__(self, iterable: Iterable | None = None) -> None:
        self.iterable = iterable
        self.n = 0.0

    def __iter__(self):
        return iter(self.iterable if self.iterable is not None else ())

    def update(self, n: float = 1) -> None:
        self.n += n

    def set_postfix_str(self, text: str) -> None:
        pass

    def close(self) -> None:
        pass


def progress_bar(iterable: Iterable | None = None, *, show: bool, **options: Any):
    """A tqdm bar over `iterable` (or counting to `total=`) when `show` and stderr is a terminal,
    else a silent stand-in with the same methods (update, set_postfix_str, close, n)."""
    if show and sys.stderr.isatty():
        from tqdm import tqdm
        return tqdm(iterable, **options)
    return _Silent(iterable)
