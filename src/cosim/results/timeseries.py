"""The text of timeseries.csv: every variant's samples in one long-format CSV, block by block, each
value to 10 significant digits, formatted in C (orjson)."""

from __future__ import annotations

from typing import Iterable, Iterator

import numpy as np

from .run import Run

#: rows of timeseries.csv formatted at a time (about 200 KB of text for 30 columns: stays in cache)
CSV_BLOCK_ROWS = 500
#: significant digits of the values in timeseries.csv
CSV_DIGITS = 10
#: the powers of ten a float holds exactly
_EXACT_POWERS_OF_TEN = np.array([float(10 ** k) for k in range(23)])


def round_significant(x: np.ndarray, digits: int) -> np.ndarray:
    """`x` rounded to `digits` significant digits, the same floats as Python's f"{v:.{digits}g}" read
    back (whose shortest repr is that decimal). Zeros, non-finite values and magnitudes whose scaling
    power of ten is not an exact float (below about 1e-13 or from 1e32 for 10 digits) are returned as
    they are."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        magnitude = np.abs(x)
        usable = magnitude < np.inf
        usable &= magnitude > 0
        magnitude[~usable] = 1.0
        shift = (digits - 1) - np.floor(np.log10(magnitude, out=magnitude)).astype(np.int64)
        usable &= np.abs(shift) < _EXACT_POWERS_OF_TEN.size
        unusable = ~usable
        shift[unusable] = 0
        up = shift >= 0
        if up.all():  # the usual case: no magnitude from 10**digits
            scale = _EXACT_POWERS_OF_TEN[shift]
            scaled = x * scale  # one rounding: within 1e-6 of the exact value
            whole = np.rint(scaled)
            rounded = whole / scale
        else:
            scale = _EXACT_POWERS_OF_TEN[np.abs(shift)]
            scaled = np.where(up, x * scale, x / scale)
            whole = np.rint(scaled)
            rounded = np.where(up, whole / scale, whole * scale)
        np.copyto(rounded, x, where=unusable)
        # within that error of a half the product may round either way: those few go through Python
        whole -= scaled
        near_half = np.flatnonzero((np.abs(whole, out=whole) > 0.5 - 4e-6) & usable)
    for i in near_half.tolist():
        rounded.flat[i] = float(f"{x.flat[i]:.{digits}g}")
    return rounded


def _kept(run: Run) -> Run:
    """The run with only the series its scenario keeps (`simulation.keep`, recorded in its info), time first."""
    keep = getattr(run, "info", {}).get("series_kept")
    if not keep:
        return run
    from dataclasses import replace
    return replace(run, series={k: v for k, v in run.series.items() if k == "time" or k in keep})


def timeseries_csv_blocks(results: Iterable[Run], digits: int | None = CSV_DIGITS) -> Iterator[bytes]:
    """The long-format CSV of all variants, block by block: the header, then each variant's rows
    (a `variant` column, then SI-unit columns).

    Every value is rounded to `digits` significant digits, 10 by default (as `%.10g`; below 1e-13 or
    from 1e32 in magnitude, written in full; None: not rounded, every float read back exactly) and
    written as the shortest decimal of that float (25.0, 0.00006981317008), `nan` where
    a variant lacks a column. orjson formats the numbers (Ryu, in C: Table 3.1's 560,000 values in
    ~15 ms, where Python's own formatting takes ~150 ms); a block holding an infinity, which JSON
    cannot write, is formatted with Python's repr."""
    import orjson

    results = [_kept(r) for r in results]
    columns = list(results[0].series)
    for r in results[1:]:
        columns += [c for c in r.series if c not in columns]
    # a column named by an FMU may hold a comma (an FMI 3 array element "m[1, 2]", FMI 2 "T[1,2]")
    yield ("variant," + ",".join(map(_csv_field, columns)) + "\n").encode()
    for r in results:
        prefix = (_csv_field(r.name) + ",").encode()
        n = len(r.series["time"])
        for start in range(0, n, CSV_BLOCK_ROWS):  # a bounded block at a time, whatever the run's length
            stop = min(n, start + CSV_BLOCK_ROWS)
            data = np.empty((stop - start, len(columns)))
            for j, c in enumerate(columns):
                data[:, j] = r.series[c][start:stop] if c in r.series else np.nan
            if digits is not None:
                data = round_significant(data, digits)
            if np.isinf(data).any():
                yield b"".join(prefix + ",".join(map(repr, row)).encode() + b"\n" for row in data.tolist())
                continue
            # [[a,b],[c,d]] -> a,b\nc,d; JSON's null is a NaN (an infinity was excluded above)
            text = orjson.dumps(data, option=orjson.OPT_SERIALIZE_NUMPY)[2:-2]
            if np.isnan(data).any():
                text = text.replace(b"null", b"nan")
            yield prefix + text.replace(b"],[", b"\n" + prefix) + b"\n"


def _csv_field(text: str) -> str:
    """A CSV field, quoted when it holds a comma, a quote or a line break (RFC 4180)."""
    if any(c in text for c in ',"\r\n'):
        return '"' + text.replace('"', '""') + '"'
    return text
