"""Shared plotting conventions: matplotlib on the Agg backend, atomic PNG writes, variant colours
(conventional red, resonance blue, and every variant one colour in every figure: `colour`)."""

from __future__ import annotations

import os
from pathlib import Path

#: colours used for the conventional and resonance setups in every plot
VARIANT_COLOURS = {"conventional": "tab:red", "resonance": "tab:blue"}
#: the colours of the committed scenarios' other variants, by name: a variant has one colour in every figure
#: (the report's, its study's, a design's); variants of one scenario have different ones
NAMED_COLOURS = {
    "spring": "tab:blue", "resonance-case2": "tab:purple", "resonance-published": "tab:cyan",
    "resonance-two-parameter": "tab:green", "gravity-conventional": "tab:red", "gravity-without-preload": "tab:gray",
    "gravity-with-preload": "black", "no-gravity": "tab:gray", "vertical": "tab:green", "horizontal": "tab:orange",
    "inclined": "tab:purple", "relief-2.5bar": "tab:green", "relief-5bar": "tab:orange", "relief-7.5bar": "tab:purple",
    "relief-10bar": "tab:brown", "spline": "tab:green", "coupled": "tab:purple", "smooth": "tab:green",
    "switching": "tab:purple", "smooth-relief-2bar": "tab:olive", "switching-relief-2bar": "tab:brown",
    "base": "tab:green", "loaded-7.5bar": "tab:purple"}
OTHER_COLOURS = ["tab:green", "tab:purple", "tab:orange", "tab:brown", "tab:gray", "tab:olive", "tab:cyan", "black"]


def colour(variant: str, index: int = 0) -> str:
    """The colour of a variant, the same in every figure: its own (`NAMED_COLOURS`), else by its
    conventional/resonance name part (a-conventional, 5bar-resonance, 1bar-126.4-spring), else one fixed
    by its name (crc32; `index` is not used, kept for the callers that pass it)."""
    import zlib
    if variant in VARIANT_COLOURS or variant in NAMED_COLOURS:
        return VARIANT_COLOURS.get(variant) or NAMED_COLOURS[variant]
    for key, c in (*VARIANT_COLOURS.items(), ("spring", VARIANT_COLOURS["resonance"])):
        if variant.endswith(f"-{key}") or variant.startswith(f"{key}-"):
            return c
    return OTHER_COLOURS[zlib.crc32(variant.encode()) % len(OTHER_COLOURS)]


def plt():
    """matplotlib.pyplot on the Agg backend (no display needed)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def save(fig, path: Path, dpi: int = 110, tight: bool = True, palette: bool = False) -> str:
    """Write a figure atomically as PNG (laid out tight, unless its own margins are set: `tight` False);
    returns its file name for the Markdown link. `palette`: as 256 colours (Pillow's octree quantiser, no
    dither: the same bytes every time, a quarter of the size; for a figure drawn once per scenario pair)."""
    if tight:
        fig.tight_layout()
    from .atomic import temporary_prefix
    tmp = path.with_name(f"{temporary_prefix(path)}{os.urandom(4).hex()}.tmp")
    try:
        fig.savefig(tmp, dpi=dpi, format="png")
        if palette:
            from PIL import Image
            with Image.open(tmp) as image:
                quantised = image.convert("RGB").quantize(256, method=Image.Quantize.FASTOCTREE,
                                                          dither=Image.Dither.NONE)
            quantised.save(tmp, format="png", optimize=True)
        tmp.replace(path)
    except OSError as exc:  # the error names the figure (a full disk says only 'No space left')
        raise OSError(exc.errno, exc.strerror or str(exc), str(path)) from None
    finally:
        tmp.unlink(missing_ok=True)
        plt().close(fig)
    return path.name
