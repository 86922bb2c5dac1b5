# Two commands on a fresh machine: `make demo` and `make test` (each runs `setup` first).
SHELL := /bin/bash
VENV ?= .venv
PYTHON ?= python3
PY := $(VENV)/bin/python
# CPU machines: this pin takes the CPU wheel where one is on disk (this project's machines);
# on a GPU machine the same pin installs PyPI's CUDA build. Override to taste:
#   make setup TORCH_SPEC='torch==2.13.0 --index-url https://download.pytorch.org/whl/cpu'
TORCH_SPEC ?= torch==2.13.0
# Headless OpenGL: EGL (preferred) and OSMesa (fallback), Debian 12 package names.
APT_PACKAGES := libegl1 libegl-mesa0 libgl1-mesa-dri libopengl0 libosmesa6
STAMP := $(VENV)/.setup-done
PYTEST_ARGS ?=

.PHONY: setup system-packages demo test test-learning lint format type pytest docs clean

setup: system-packages $(STAMP)

system-packages:
	@if ! command -v dpkg >/dev/null 2>&1; then \
	  echo "setup: no dpkg here; install EGL or OSMesa libraries yourself (see README)"; exit 0; fi; \
	missing=""; for p in $(APT_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then sudo=""; else sudo="sudo"; fi; \
	  echo "setup: installing$$missing"; \
	  $$sudo apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$sudo apt-get install -y -qq --no-install-recommends $$missing; \
	fi

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q $(TORCH_SPEC)
	$(PY) -m pip install -q -e '.[dev]'
	touch $(STAMP)

# A small real example, each step saying what its numbers mean: one random pixel episode of
# reach_site; a short TD3 run on reach_site_features (6000 agent steps, about a minute on 2 CPU
# cores) written to logs/demo/td3/reach_site_features_<N>/ and evaluated with a video; last, the
# published TD3 agent of results/cpu_features/hub/ (100k steps) on the 50 episodes of its card,
# and the random and zero-action policies on the first 30 of them: the baseline estimate every
# report and card quotes (harness.agents.baselines.ESTIMATE_EPISODES).
demo: setup
	@echo "== 1/4 reach_site from pixels, one episode of uniform random actions: what no learning scores"
	$(PY) -m harness.demo --skip-build-all
	@echo "== 2/4 TD3 on reach_site_features for 6000 agent steps: far below the ~60k it needs to"
	@echo "   reach the target clearly with this small net, so expect returns at the random policy's level"
	$(PY) -m harness.train --algo td3 --env reach_site_features -n 6000 --eval-freq 6000 --eval-episodes 5 \
	  -f logs/demo --seed 0 -P --verbose 0 \
	  -params learning_starts:1000 batch_size:128 "policy_kwargs:{net_arch: [128, 128]}"
	@echo "== 3/4 that agent, 5 episodes, a video of the first"
	$(PY) -m harness.evaluate --algo td3 --env reach_site_features -f logs/demo -n 5 \
	  --env-kwargs render_quality:fast --video logs/demo/td3-reach_site_features.mp4
	@echo "== 4/4 the published TD3 agent on its card's 50 episodes, the two baselines on the first 30 of them. The agent"
	@echo "   is seed 1 of results/cpu_features (100k agent steps; the seed whose last evaluation was highest, index.yml says so)."
	@echo "   Rewards per control step lie in [0, 1], so a return is at most 250 (125 agent steps x action repeat 2):"
	@echo "   episodes where the arm reaches the site and stays there score tens to over 200, those where it misses near 0."
	$(PY) -m harness.evaluate --model results/cpu_features/hub/td3-reach_site_features/td3-reach_site_features.zip \
	  -n 50 --env-kwargs render_quality:fast --video logs/demo/published-td3-reach_site_features.mp4
	$(PY) -m harness.evaluate --algo random --env reach_site_features -n 30
	$(PY) -m harness.evaluate --algo zero --env reach_site_features -n 30
	@echo "== the agent's mean is its card's, results/cpu_features/hub/td3-reach_site_features/README.md (results.json"
	@echo "   beside it; on another CPU kind some episodes round apart); the baselines' are every report's estimate, as in"
	@echo "   README.md's table and results/cpu_features/final.md, whose figure for TD3 is the mean over 3 seeds."
	@echo "   Whether the agent beats them (95% intervals): results/cpu_features/hub/index.yml"

lint: setup
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .

format: setup
	$(VENV)/bin/ruff format .
	$(VENV)/bin/ruff check --fix .

type: setup
	$(VENV)/bin/mypy

# One pytest-xdist worker per core, each with one OpenMP/torch thread (two processes with two
# threads each slow each other several-fold on 2 cores); PYTEST_WORKERS=0 runs them in one process.
PYTEST_WORKERS ?= auto
# make test leaves out the tests marked long (TD3's 6-8 minute learning test): make test-learning
# runs them, and CI (.ci/run) runs both. A -m in PYTEST_ARGS replaces this selection.
PYTEST_MARKERS ?= not long
pytest: setup
	OMP_NUM_THREADS=$${OMP_NUM_THREADS:-1} $(PY) -m pytest -n $(PYTEST_WORKERS) --dist loadgroup -m "$(PYTEST_MARKERS)" $(PYTEST_ARGS)

test: lint type pytest

# The learning tests alone (marker learning: TD3 on reach_duplo_features, DrQ-v2 on a synthetic
# pixel task, VPG on CartPole; 7-9 minutes here); make test runs all but TD3's (marker long).
test-learning: setup
	OMP_NUM_THREADS=$${OMP_NUM_THREADS:-1} $(PY) -m pytest -n $(PYTEST_WORKERS) -m learning $(PYTEST_ARGS)

# The documentation site (mkdocs.yml: docs/ and the API reference from the docstrings) into
# site/, offline, every warning (a broken link or anchor, a page left out of the nav) an error.
docs: setup
	$(VENV)/bin/mkdocs build --strict

clean:
	rm -rf $(VENV) .mypy_cache .ruff_cache .pytest_cache *.egg-info site
