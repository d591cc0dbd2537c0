"""Plain-text tables, as the commands and tools print them: columns padded, numbers in
short scientific notation and right-aligned."""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence


def fmt(value: object, digits: int = 2) -> str:
    """A table cell: floats in short scientific notation, None as '-', the rest as str."""
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if value == 0:
            return "0"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        if 1e-3 <= abs(value) < 1e5:
            return f"{value:.{digits + 1}g}"
        return f"{value:.{digits}e}"
    return str(value)


def table(headers: Sequence[str], rows: Iterable[Sequence[object]], digits: int = 2) -> str:
    """A plain-text table, columns padded to their widest cell; numbers right-aligned."""
    body = [[fmt(c, digits) for c in row] for row in rows]
    numeric = [
        all(_numeric(row[i]) for row in body) if body else False for i in range(len(headers))
    ]
    widths = [max([len(h)] + [len(row[i]) for row in body]) for i, h in enumerate(headers)]

    def line(cells: Sequence[str]) -> str:
        return "  ".join(
            c.rjust(w) if num else c.ljust(w)
            for c, w, num in zip(cells, widths, numeric, strict=True)
        ).rstrip()

    return "\n".join([line(headers), line(["-" * w for w in widths])] + [line(r) for r in body])


def _numeric(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return cell in ("-", "nan", "inf", "-inf")
    return True
