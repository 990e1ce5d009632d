# grasp-opt: the two commands of the README, and the virtual environment they set up.
#   make demo   - the main job: a demo grasp, end to end (scene, sensors, planner, harness, picture); installs the
#                 sim extra only
#   make test   - lint, format check and the test suite, against a real (non-editable) install of the dev extra
#   make docs   - the documentation site in site/ (mkdocs build --strict; the docs extra)
PYTHON ?= python3
VENV   ?= .venv
BIN     = $(VENV)/bin
export MUJOCO_GL ?= egl

.PHONY: demo test venv install lint clean docs

# The virtual environment and each install's stamp: make demo installs the sim extra (the planner and the
# simulator, nothing more), make test the dev extra (sim + the test, lint, docs, ray, cvxpy and viser packages).
$(BIN)/.venv-made:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip setuptools wheel
	touch $@

$(BIN)/.sim-installed: pyproject.toml $(BIN)/.venv-made
	$(BIN)/python -m pip install --quiet ".[sim]"
	touch $@

$(BIN)/.dev-installed: pyproject.toml $(BIN)/.venv-made
	$(BIN)/python -m pip install --quiet ".[dev]"
	touch $@

venv: $(BIN)/.dev-installed

# Reinstall the package itself (not its dependencies) so that tests and demo run what a user installs.
REINSTALL = $(BIN)/python -m pip install --quiet --no-deps --no-build-isolation --force-reinstall .

install: $(BIN)/.dev-installed
	$(REINSTALL)

demo: $(BIN)/.sim-installed
	$(REINSTALL)
	$(BIN)/grasp-opt demo

lint: $(BIN)/.dev-installed
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

test: install lint
	cd tests && $(abspath $(BIN))/pytest -q -n auto --dist worksteal --durations=15

# The site: docs/ -> site/ (open site/index.html). --strict fails on any warning (broken links, docstrings).
# The docs extra's packages only (pyproject.toml, checked equal by tests/test_docs.py): mkdocstrings reads the
# source tree, so the package itself is not reinstalled.
DOCS_PACKAGES = "mkdocs-material>=9.5" "mkdocstrings[python]>=0.26"
$(BIN)/.docs-installed: $(BIN)/.venv-made
	$(BIN)/python -m pip install --quiet $(DOCS_PACKAGES)
	touch $@

docs: $(BIN)/.docs-installed
	NO_MKDOCS_2_WARNING=1 $(BIN)/mkdocs build --strict

clean:
	rm -rf $(VENV) build *.egg-info site
