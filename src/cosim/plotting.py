"""Shared plotting conventions: matplotlib on the Agg backend, atomic PNG writes, variant colours
(conventional red, resonance blue, everywhere)."""

from __future__ import annotations

import os
from pathlib import Path

#: colours used for the conventional and resonance setups in every plot
VARIANT_COLOURS = {"conventional": "tab:red", "resonance": "tab:blue"}
OTHER_COLOURS = ["tab:green", "tab:purple", "tab:orange", "tab:brown", "tab:gray", "tab:olive", "tab:cyan", "black"]


def colour(variant: str, index: int) -> str:
    """The colour of a variant: by its conventional/resonance name part, else the index-th other colour."""
    for key, c in VARIANT_COLOURS.items():
        if variant == key or variant.endswith(f"-{key}") or variant.startswith(f"{key}-"):
            return c
    return OTHER_COLOURS[index % len(OTHER_COLOURS)]


def plt():
    """matplotlib.pyplot on the Agg backend (no display needed)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def save(fig, path: Path, dpi: int = 110, tight: bool = True) -> str:
    """Write a figure atomically as PNG (laid out tight, unless its own margins are set: `tight` False);
    returns its file name for the Markdown link."""
    if tight:
        fig.tight_layout()
    from .atomic import temporary_prefix
    tmp = path.with_name(f"{temporary_prefix(path)}{os.urandom(4).hex()}.tmp")
    try:
        fig.savefig(tmp, dpi=dpi, format="png")
        tmp.replace(path)
    except OSError as exc:  # the error names the figure (a full disk says only 'No space left')
        raise OSError(exc.errno, exc.strerror or str(exc), str(path)) from None
    finally:
        tmp.unlink(missing_ok=True)
        plt().close(fig)
    return path.name
