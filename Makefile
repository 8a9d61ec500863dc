# drillctl — every target installs what it needs into .venv first.
PY      ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed
DEV     := $(VENV)/.installed-dev

.PHONY: install run test test-slow paper sweeps atlas reproduce reference league bench same-numbers docs mutants clean

#: a short run of each plant kind whose kernels numba compiles (the lumped loop, the Python loop's
#: sub-steps, the field string), so that the first `drillctl run` or `make test` finds them cached
WARM    := --no-plots --no-progress --quiet --force

$(STAMP): pyproject.toml
	@echo "install: creating $(VENV) with $(PY)"
	$(PY) -m venv $(VENV)
	@echo "install: upgrading pip"
	$(BIN)/pip install -q --upgrade pip
	@echo "install: drillctl and its dependencies (numpy, scipy, numba, h5py, matplotlib, ...), pip listing each package"
	$(BIN)/pip install -e .
	@echo "install: compiling the kernels once (numba; a first run or test would wait for it)"
	$(BIN)/drillctl run scenarios/single_friction.yaml -s duration=0.05 $(WARM) -o $(VENV)/warm-up/lumped & pid=$$!; \
	$(BIN)/drillctl run scenarios/surface_only.yaml -s duration=0.2 $(WARM) -o $(VENV)/warm-up/sensed \
	  && $(BIN)/drillctl run scenarios/field_well_b.yaml -s duration=0.05 -c lqr $(WARM) -o $(VENV)/warm-up/field; \
	st=$$?; wait $$pid && exit $$st
	touch $(STAMP)

$(DEV): $(STAMP)
	@echo "install: the test tools (pytest, pytest-xdist, hypothesis, xarray, h5netcdf, dask, gymnasium, control, ruff)"
	$(BIN)/pip install -e ".[dev]"
	@echo "install: done; the drillctl command is $(BIN)/drillctl"
	touch $(DEV)

install: $(DEV)  ## create .venv and install drillctl with its test tools (pytest, xarray, dask, hypothesis)

run: $(STAMP)  ## install drillctl alone and run the main job on a shipped scenario
	$(BIN)/drillctl run scenarios/step_friction.yaml --force

TEST_JOBS ?= 2

test: $(DEV)   ## ruff, then the default test run on TEST_JOBS processes (pytest-xdist): a line per test file as it completes
	$(BIN)/ruff check drillctl tests benchmarks scripts examples
	$(BIN)/python -m pytest -q -n $(TEST_JOBS) --dist worksteal

test-slow: $(DEV)  ## the long checks marked slow: the CI reproduction, the README's commands, fault injection at every moment, Dask, stability
	$(BIN)/python -m pytest -q -n $(TEST_JOBS) --dist worksteal -m slow

paper: $(STAMP)    ## run every Section 4.1-4.4 scenario into results/
	for f in scenarios/single_friction.yaml scenarios/friction_noise_g1.yaml scenarios/friction_noise_g200.yaml \
	         scenarios/step_friction.yaml scenarios/two_frictions.yaml; do \
	  $(BIN)/drillctl run $$f --force --no-progress --quiet || exit $$?; done
	$(BIN)/drillctl compare results/friction_noise_g1 results/friction_noise_g200 -c adaptive --force \
	  --out results/fig08_09_noise --title "Figs 8-9: adaptive, g = 1 vs g = 200 N²m²"
	$(BIN)/drillctl report --readme README.md --choices
	$(BIN)/python scripts/gen_docs.py

JOBS    ?= 2
REF     ?= HEAD
SWEEPS  := scenarios/sweeps/fig06_noise.yaml scenarios/sweeps/fig18a_window.yaml \
           scenarios/sweeps/fig18b_ts.yaml scenarios/sweeps/fig19a_horizon.yaml \
           scenarios/sweeps/fig19b_ar_order.yaml scenarios/sweeps/fig16_17_spectrum.yaml \
           scenarios/sweeps/fig21_elements.yaml scenarios/sweeps/sensing_noise.yaml \
           scenarios/sweeps/sensing_delay.yaml scenarios/sweeps/sensing_surface.yaml \
           scenarios/sweeps/field_speed_length.yaml scenarios/sweeps/rig_speed_depth.yaml \
           scenarios/sweeps/rig_speed_inclination.yaml scenarios/sweeps/bit_rock_map.yaml \
           scenarios/sweeps/bit_rock_onset.yaml

sweeps: $(STAMP)   ## the Section 4.2/4.5/4.6/4.7 studies (Figs 6, 16-17, 18a, 18b, 19a, 19b, 21) and the sensing, field, rig-sensing map and bit-rock map studies (beyond the paper) into results/sweeps/; resumable; then the README tables
	@status=0; for f in $(SWEEPS); do \
	  $(BIN)/drillctl sweep $$f --jobs $(JOBS) --no-progress || status=$$?; done; \
	$(BIN)/python scripts/fig_rig_map.py --axis md --out docs/img/rig_speed_depth.png || status=$$?; \
	$(BIN)/python scripts/fig_rig_map.py --axis inclination --out docs/img/rig_speed_inclination.png || status=$$?; \
	$(BIN)/drillctl report --readme README.md || status=$$?; \
	$(BIN)/python scripts/gen_docs.py || status=$$?; exit $$status

atlas: $(STAMP)    ## the atlas (beyond the paper: 10^4 Sobol samples of the friction space, adaptive vs LQG vs LQR; and 1024 of them with every built-in controller) into results/sweeps/atlas*/; resumable; then its figures into docs/img and the README's atlas block
	$(BIN)/drillctl sweep scenarios/sweeps/atlas.yaml --jobs $(JOBS) --no-progress
	$(BIN)/drillctl sweep scenarios/sweeps/atlas_baselines.yaml --jobs $(JOBS) --no-progress
	cp results/sweeps/atlas/atlas_lqg.png results/sweeps/atlas/atlas_lqr.png docs/img/
	$(BIN)/drillctl report --readme README.md

reproduce: $(STAMP)  ## every study (4.1-4.7) into results/reproduction/, then REPORT.md and REPORT.html; exit 1 when a claim moved from results/reference/
	$(BIN)/drillctl reproduce --jobs $(JOBS)

reference: $(STAMP)  ## rewrite the expected values results/reference/reproduce{,-quick}.json from this code (review the diff)
	$(BIN)/drillctl reproduce --jobs $(JOBS) --update-reference
	$(BIN)/drillctl reproduce --quick --jobs $(JOBS) --update-reference

league: $(STAMP)   ## every shipped scenario x every built-in controller and the example user controller; the README's league table
	$(BIN)/drillctl league -c examples.pi_antiwindup:PIAntiWindup --readme README.md

bench: $(DEV)  ## performance benchmarks: prints a table, writes results/benchmarks/latest.json
	$(BIN)/python benchmarks/run.py --readme README.md

docs: $(STAMP)     ## docs/scenarios.md and the generated tables of docs/results.md and docs/studies.md
	$(BIN)/python scripts/gen_docs.py

same-numbers: $(DEV)  ## every shipped scenario's and sweep's CSV identical to REF's (timing columns aside)
	$(BIN)/python scripts/same_numbers.py --ref $(REF) --jobs $(JOBS)

mutants: $(DEV)  ## apply each bug of scripts/mutants.yaml alone to a scratch copy, run the tests covering its file: killed/survived, kill rate (exit 1 if one survived)
	$(BIN)/python scripts/mutants.py

clean:
	rm -rf results/*/ .pytest_cache
