"""The run's results printed: a table, or JSON."""

from __future__ import annotations

from dataclasses import asdict

from tools.bench.figures import Result


def ms(seconds: float) -> str:
    return f"{seconds * 1e3:9.3f} ms"


def format_table(info: dict[str, str], results: list[Result], skipped: dict[str, str]) -> str:
    lines = ["eggscene benchmarks", *(f"  {k}: {v}" for k, v in info.items()), ""]
    lines.append(
        f"{'section':<12} {'figure':<58} {'median':>12} {'spread':>6} {'ratio':>9}  baseline / goal"
    )
    for r in results:
        ratio = f"{r.ratio:8.3g}x" if r.ratio is not None else ""
        base = r.baseline or ""
        if r.baseline_timing is not None:
            base += f" ({ms(r.baseline_timing.median).strip()})"
        if r.goal:
            base += f"; goal: {r.goal}: {'met' if r.met else 'MISSED'}"
        extra = ", ".join(
            f"{k} {v:.3g}" if isinstance(v, float) else f"{k} {v}" for k, v in r.extra.items()
        )
        if extra:
            base += f" [{extra}]"
        lines.append(
            f"{r.section:<12} {r.name:<58} {ms(r.timing.median)} "
            f"{r.timing.spread:>6} {ratio:>9}  {base}"
        )
    for section, why in skipped.items():
        lines.append(f"{section:<12} skipped: {why}")
    lines.append("")
    lines.append("ratio = this figure's median / its baseline's median, both measured in this run")
    return "\n".join(lines)


def to_json(info: dict[str, str], results: list[Result], skipped: dict[str, str]) -> dict:
    rows = []
    for r in results:
        row = asdict(r)
        row["ratio"] = r.ratio
        rows.append(row)
    return {"machine": info, "results": rows, "skipped": skipped}
