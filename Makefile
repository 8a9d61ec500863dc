# drillctl — every target installs what it needs into .venv first.
PY      ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed

.PHONY: install run test test-slow paper bench clean

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --upgrade pip >/dev/null
	$(BIN)/pip install -e ".[dev]"
	touch $(STAMP)

install: $(STAMP)  ## create .venv and install drillctl with its test tools

run: $(STAMP)      ## the main job on a shipped scenario
	$(BIN)/drillctl run scenarios/step_friction.yaml

test: $(STAMP)     ## the default test run (a few minutes)
	$(BIN)/python -m pytest -q

test-slow: $(STAMP)  ## long reproductions and 60 s stability runs
	$(BIN)/python -m pytest -q -m slow

paper: $(STAMP)    ## run every Section 4.1-4.4 scenario into results/
	for f in scenarios/single_friction.yaml scenarios/friction_noise_g1.yaml scenarios/friction_noise_g200.yaml \
	         scenarios/step_friction.yaml scenarios/two_frictions.yaml; do \
	  $(BIN)/drillctl run $$f --no-progress || exit $$?; done

clean:
	rm -rf results/*/ .pytest_cache
