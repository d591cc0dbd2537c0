"""The benchmarks, a module per section; `python -m tools.bench` runs them (`tools.bench.cli`
says what each section measures)."""

from tools.bench.cli import main
from tools.bench.figures import Result, Timing, measure
from tools.bench.interaction import UploadCounter

__all__ = ["Result", "Timing", "UploadCounter", "main", "measure"]
