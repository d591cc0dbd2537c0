"""The grader's corpus (tests/data/light_term): its mistake files are generated from the
correct bases by make_corpus.py, and the committed ones are exactly what it writes. No GL."""

from __future__ import annotations

import importlib.util
from pathlib import Path

CORPUS = Path(__file__).resolve().parents[1] / "data" / "light_term"


def _make_corpus():
    spec = importlib.util.spec_from_file_location("make_corpus", CORPUS / "make_corpus.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_committed_mistakes_are_what_make_corpus_writes():
    expected = _make_corpus().mistakes()
    committed = {p.name: p.read_text() for p in (CORPUS / "mistakes").glob("*.glsl")}
    assert committed == expected, "run: python tests/data/light_term/make_corpus.py"


def test_every_mistake_differs_from_its_base_and_names_its_id():
    corpus = _make_corpus()
    bases = corpus.bases()
    for name, text in corpus.mistakes().items():
        mistake, base, _ = name.split(".")
        assert text.startswith(f"// mistake: {mistake}\n")
        assert text.split("\n", 1)[1] != bases[base]
