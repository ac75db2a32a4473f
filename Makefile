# Two commands do everything on a fresh machine: `make demo` and `make test` (`make test-all`
# adds the slow tier, as CI does).
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo demo-abstract test test-all test-slow static lint bench bench-calibration domains models render view clean notebooks notebooks-html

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
	$(BIN)/python bench/insertion.py --shapes hexagon,triangle,cross,star5
	$(BIN)/python bench/drake_world.py --episodes 10 --pieces 10 --seed 0
	$(BIN)/python bench/drake_world.py --episodes 10 --pieces 10 --seed 0 --disturbance 5
	$(BIN)/python bench/grip_trace.py
	$(BIN)/python bench/replay.py
	$(BIN)/python bench/pomdp_decisions.py --episodes 10 --simulations 300
	$(BIN)/python bench/pomdp.py --jobs 2 --drake-episodes 0
	$(BIN)/python bench/pomdp.py --drake-only --drake-planners pomcp,fast-downward --jobs 2
	$(MAKE) bench-calibration

# The calibration report and its closed loop (thesis against calibrated beliefs): the
# held-out measurement, then the calibrated episodes beside bench/drake_world.py's.
CAL_ABSTRACT := --world abstract --pieces 10 --episodes 200 --seed 0 --planners tamp-htn:htn \
	--wrong-answer-rate 0.05 --grasp-failure-rate 0.05 --poor-grasp-rate 0.1 --pose-errors --jobs 2
bench-calibration: $(STAMP)
	$(BIN)/python bench/calibration.py --targets abstract,drake-default,drake-hard --scenes 100
	rm -rf bench/results/calibration-drake bench/results/calibration-abstract-*
	$(BIN)/tamp evaluate --world drake --pieces 10 --episodes 10 --seed 0 \
		--planners tamp-htn:htn --noise-model tamp/data/noise-models/drake-default.json \
		--jobs 2 -o bench/results/calibration-drake
	$(BIN)/tamp evaluate $(CAL_ABSTRACT) -o bench/results/calibration-abstract-thesis
	$(BIN)/tamp evaluate $(CAL_ABSTRACT) --noise-model tamp/data/noise-models/abstract.json \
		-o bench/results/calibration-abstract-calibrated
	$(BIN)/python bench/calibration.py --report-only \
		--drake-episodes bench/results/drake-world,bench/results/calibration-drake \
		--drake-about "ten seeded ten-piece episodes, tamp-htn on the htn encoding, physical insertion: thesis by python bench/drake_world.py (bench/results/drake-world), calibrated with the drake-default noise model (bench/results/calibration-drake)" \
		--abstract-episodes bench/results/calibration-abstract-thesis,bench/results/calibration-abstract-calibrated \
		--abstract-about "200 seeded ten-piece episodes, tamp-htn on the htn encoding, faults wrong 0.05, grasp 0.05, poor 0.1 and pose errors; calibrated with the abstract noise model"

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
