# The README's two commands: `make run` and `make test`, each from a fresh clone.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
SCENE ?= scenes/two_lights.yaml

.PHONY: run test lint bench clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip

$(VENV)/.installed: pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install -q -e .
	touch $@

$(VENV)/.installed-test: pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install -q -e '.[test]'
	touch $@ $(VENV)/.installed

run: $(VENV)/.installed
	$(BIN)/eggscene run $(SCENE)

test: $(VENV)/.installed-test
	$(BIN)/ruff check .
	$(BIN)/python -m pytest -q

# Benchmarks, with pyrender (the peer) in a venv of its own: its pins clash with the test extra.
.venv-bench/bin/python:
	$(PYTHON) -m venv .venv-bench
	.venv-bench/bin/python -m pip install -q pyrender

# The practical limit, a minimal Phong renderer in moderngl (tools/peers), in a venv of its own too.
.venv-moderngl/bin/python:
	$(PYTHON) -m venv .venv-moderngl
	.venv-moderngl/bin/python -m pip install -q moderngl numpy

bench: $(VENV)/.installed-test .venv-bench/bin/python .venv-moderngl/bin/python
	$(BIN)/python -m tools.bench --pyrender-python .venv-bench/bin/python \
		--moderngl-python .venv-moderngl/bin/python $(BENCH_ARGS)

lint: $(VENV)/.installed-test
	$(BIN)/ruff check .

clean:
	rm -rf $(VENV) .venv-bench .venv-moderngl build *.egg-info
