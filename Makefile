# grasp-opt: the two commands of the README, and the virtual environment they set up.
#   make demo   - the main job: a demo grasp, end to end (scene, sensors, planner, harness, picture)
#   make test   - lint, format check and the test suite, against a real (non-editable) install
#   make docs   - the documentation site in site/ (mkdocs build --strict; the docs extra)
PYTHON ?= python3
VENV   ?= .venv
BIN     = $(VENV)/bin
export MUJOCO_GL ?= egl

.PHONY: demo test venv install lint clean docs

$(BIN)/.deps-installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip setuptools wheel
	$(BIN)/python -m pip install --quiet ".[dev]"
	touch $@

venv: $(BIN)/.deps-installed

# Reinstall the package itself (not its dependencies) so that tests and demo run what a user installs.
install: venv
	$(BIN)/python -m pip install --quiet --no-deps --no-build-isolation --force-reinstall .

demo: install
	$(BIN)/grasp-opt demo

lint: venv
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

test: install lint
	cd tests && ../$(BIN)/pytest -q --durations=15

# The site: docs/ -> site/ (open site/index.html). --strict fails on any warning (broken links, docstrings).
# The docs extra's packages only (pyproject.toml, checked equal by tests/test_docs.py): mkdocstrings reads the
# source tree, so the package itself is not reinstalled.
DOCS_PACKAGES = "mkdocs-material>=9.5" "mkdocstrings[python]>=0.26"
$(BIN)/.docs-installed: $(BIN)/.deps-installed
	$(BIN)/python -m pip install --quiet $(DOCS_PACKAGES)
	touch $@

docs: $(BIN)/.docs-installed
	NO_MKDOCS_2_WARNING=1 $(BIN)/mkdocs build --strict

clean:
	rm -rf $(VENV) build *.egg-info site
