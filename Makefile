# Two commands do everything on a fresh machine: `make demo` and `make test` (`make test-all`
# adds the slow tier, as CI does).
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo demo-abstract test test-all test-slow static lint bench domains models render view clean notebooks notebooks-html

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q -e ".[dev]"
	touch $(STAMP)

# The main job: the ten-piece kit on the two simulated WAMs (tamp-htn on the htn encoding, seed
# 0), headless, with a progress bar; writes the replay build/episode.html (open it in a browser)
# and the event log build/episode-log.json.
demo: $(STAMP)
	$(BIN)/tamp run --world drake

# The same kind of episode in the abstract world (no physics: seconds instead of minutes), then
# the Drake scene as the Kinect sees it.
demo-abstract: $(STAMP)
	$(BIN)/tamp run --world abstract --pieces 10 --planner tamp-htn --encoding htn --seed 1 \
		--log build/demo-episode.json
	$(BIN)/tamp render -o build/scene.png

# Lint, formatting and type checks, then the fast tier (the tests not marked slow: minutes).
test: static
	$(BIN)/python -m pytest

# Every test, the slow tier included (Drake episodes, the hostile-input corpus on every
# command, signal sweeps): what CI runs (.ci/run), on TEST_JOBS workers (pytest-xdist).
TEST_JOBS ?= 2
test-all: static
	$(BIN)/python -m pytest -m "" -n $(TEST_JOBS)

# The slow tier alone.
test-slow: $(STAMP)
	$(BIN)/python -m pytest -m slow -n $(TEST_JOBS)

static: $(STAMP)
	$(BIN)/ruff check tamp tests bench
	$(BIN)/ruff format --check tamp tests bench
	$(BIN)/mypy tamp

lint: $(STAMP)
	$(BIN)/ruff check --fix tamp tests bench
	$(BIN)/ruff format tamp tests bench

domains: $(STAMP)
	$(BIN)/tamp export --examples -o domains/shape_sorter

models: $(STAMP)
	$(BIN)/python -m tamp.sim.models

render: $(STAMP)
	$(BIN)/tamp render -o build/scene.png
	$(BIN)/tamp render --camera overview -o build/scene-overview.png

view: $(STAMP)
	$(BIN)/tamp view

bench: $(STAMP)
	$(BIN)/python bench/planners.py
	$(BIN)/python bench/htn_engine.py
	$(BIN)/python bench/aries_suite.py
	$(BIN)/python bench/compare.py
	$(BIN)/python bench/chapter6.py --episodes 10
	$(BIN)/python bench/evaluate_10pieces.py --episodes 10
	$(BIN)/python bench/motion.py
	$(BIN)/python bench/perception.py
	$(BIN)/python bench/sim.py
	$(BIN)/python bench/drake_world.py --episodes 10 --pieces 10 --seed 0

# JupyterLab on notebooks/, served on localhost only (installs the notebooks extra first).
# Extra options go in LAB_ARGS, e.g. `make notebooks LAB_ARGS="--no-browser --allow-root"`.
NOTEBOOK_STAMP := $(VENV)/.notebooks-installed
$(NOTEBOOK_STAMP): $(STAMP)
	$(BIN)/python -m pip install -q -e ".[dev,notebooks]"
	touch $(NOTEBOOK_STAMP)

notebooks: $(NOTEBOOK_STAMP)
	$(BIN)/jupyter lab --ServerApp.ip=127.0.0.1 --ServerApp.root_dir=notebooks $(LAB_ARGS)

# Each notebook run in full (not test mode), rendered to docs/notebooks/NN-name.html.
notebooks-html: $(STAMP)
	TAMP_NOTEBOOK_TEST=0 $(BIN)/jupyter nbconvert --to html --execute \
		--ExecutePreprocessor.timeout=600 --output-dir docs/notebooks notebooks/*.ipynb

clean:
	rm -rf $(VENV) build .pytest_cache .mypy_cache .ruff_cache
