# pullbounds: the two commands are `make tables` and `make test`.
# Every target installs missing Debian packages and builds first.
SHELL   := /bin/bash
BUILD   ?= build
BIN     := $(BUILD)/bin
JOBS    ?= $(shell nproc)
# Debian's interpreter: it is the one with python3-h5py/numpy/matplotlib.
PYTHON  ?= /usr/bin/python3
export PYTHON

SWEEPS  := $(BUILD)/sweeps
STAGES  := $(BIN)/pullbounds-sweep $(BIN)/pullbounds-fit $(BIN)/pullbounds-verify
# The reference tables shipped in tables/ (small, compressed, committed).
TABLES  := tables/acrylic.h5 tables/mit.h5

.PHONY: all deps configure build stages test verify tables bench nightly report plots experiment experiment-clutter sanitize cluster-test docs clean

all: build

deps:
	@tools/install_deps.sh

configure: deps
	@mkdir -p $(BUILD) && cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release > $(BUILD)/configure.log 2>&1 || \
	  { cat $(BUILD)/configure.log; exit 1; }

build: configure
	@cmake --build $(BUILD) -j$(JOBS)

# Only the stage binaries (what `make tables` and `make nightly` run): a fresh
# clone's tables do not wait for the tests, the benches and the Python module.
stages: configure
	@cmake --build $(BUILD) -j$(JOBS) --target pullbounds-discretize pullbounds-sweep pullbounds-fit pullbounds-verify pullbounds-diff

test: build
	cd $(BUILD) && ctest --output-on-failure -j$(JOBS) --timeout 900

# Fast solver against the paper's Algorithm 1 on every MIT object and contact
# at the full 4 mm protocol grid and 21 rho per contact (make test does it at
# 10 mm and one rho per contact): ~20-30 min. Then the outer bounds (docs/theory.md §10) against the
# inner ones of grids h, h/2, h/4 on every MIT object and contact at 4 mm.
verify: build
	PULLBOUNDS_VERIFY_GRID=0.004 PULLBOUNDS_VERIFY_RHO=21 $(BIN)/fast_vs_reference_test --gtest_filter='Mit/*'
	PULLBOUNDS_OUTER_FULL=1 $(BIN)/outer_solver_test --gtest_filter='OuterSolver.FinerInnerIntervalsLieInsideTheOuterOne'

# `make tables` rebuilds a table only when its config, its data or a stage
# binary is newer than it (a fresh clone rebuilds both: checkout times).
tables: stages
	@$(MAKE) --no-print-directory $(TABLES)

tables/mit.h5: configs/data/butter_outline.csv
tables/%.h5: configs/%.yaml $(STAGES)
	@mkdir -p $(SWEEPS)
	$(BIN)/pullbounds-discretize $< -o $(SWEEPS)/$*.discretized.h5
	$(BIN)/pullbounds-sweep $< -o $(SWEEPS)/$*.sweep.h5
	$(BIN)/pullbounds-fit $< $(SWEEPS)/$*.sweep.h5 -o $@
	$(BIN)/pullbounds-verify $@

# Recompute the MIT bounds from scratch and flag any change against the
# committed table. Exit 3: the bounds CHANGED beyond NIGHTLY_TOL rad/m (the
# diff's valid negative answer); any other non-zero exit: the job CRASHED
# (a stage failed or a table could not be read).
NIGHTLY_TOL ?= 1e-9
nightly: stages
	@rm -rf $(BUILD)/nightly && mkdir -p $(BUILD)/nightly
	$(BIN)/pullbounds-sweep configs/mit.yaml -o $(BUILD)/nightly/mit.sweep.h5
	$(BIN)/pullbounds-fit configs/mit.yaml $(BUILD)/nightly/mit.sweep.h5 -o $(BUILD)/nightly/mit.h5
	@$(BIN)/pullbounds-diff tables/mit.h5 $(BUILD)/nightly/mit.h5 --tol $(NIGHTLY_TOL) > $(BUILD)/nightly/report.txt; \
	  rc=$$?; cat $(BUILD)/nightly/report.txt; \
	  if [ $$rc -eq 3 ]; then echo "nightly: MIT bounds CHANGED beyond $(NIGHTLY_TOL) rad/m"; \
	  elif [ $$rc -ne 0 ]; then echo "nightly: CRASHED (pullbounds-diff exit $$rc)"; fi; exit $$rc

# The paper's Table I (docs/theory.md §8): MIT from the shipped table, the n-pods from
# a table built here (build/tables/npods.h5, not shipped). `make tables`
# refreshes tables/mit.h5; the report reads it as it is.
REPORTS := reports
NPODS   := $(BUILD)/tables/npods.h5
# The discretisation error (docs/theory.md §10, pullbounds-outer): every OUTER_EVERY-th rho
# of the configs' 201 (the outer bounds cost 30-1000x a point solve, the
# fraction class most): at 10, MIT ~1.5-3 min and the n-pods ~30-40 s on 2 cores.
OUTER_EVERY ?= 10
# `make report NPOD_COUNT=150`: the n-pod families with 150 pods each instead of
# 30 (a low-noise comparison; the standard errors in table1.md say how much).
ifneq ($(NPOD_COUNT),)
NPODS   := $(BUILD)/tables/npods_$(NPOD_COUNT).h5
$(BUILD)/configs/npods_$(NPOD_COUNT).yaml: configs/npods.yaml
	@mkdir -p $(BUILD)/configs
	@echo "$(NPOD_COUNT)" | grep -Eq '^[1-9][0-9]{0,3}$$' || { echo "NPOD_COUNT=$(NPOD_COUNT): must be an integer in 1..9999"; exit 2; }
	sed 's/count: 30,/count: $(NPOD_COUNT),/' $< > $@
$(NPODS): $(BUILD)/configs/npods_$(NPOD_COUNT).yaml $(STAGES)
	@mkdir -p $(SWEEPS) $(BUILD)/tables
	$(BIN)/pullbounds-sweep $< -o $(SWEEPS)/npods_$(NPOD_COUNT).sweep.h5
	$(BIN)/pullbounds-fit $< $(SWEEPS)/npods_$(NPOD_COUNT).sweep.h5 -o $@
endif
report: build
	@$(MAKE) --no-print-directory $(NPODS)
	$(BIN)/pullbounds-report MIT=tables/mit.h5 $(NPODS) --families MIT,bipod,tripod,quadrapod --out-dir $(REPORTS)
	@cat $(REPORTS)/table1.md
	$(PYTHON) tools/tightness.py -o $(REPORTS)/tightness.md tables/acrylic.h5 tables/mit.h5
	$(BIN)/pullbounds-outer configs/mit.yaml -o $(REPORTS)/discretization_mit.csv \
	  --summary $(REPORTS)/discretization_mit.md --every $(OUTER_EVERY) > /dev/null
	$(BIN)/pullbounds-outer configs/npods.yaml -o $(REPORTS)/discretization_npods.csv \
	  --summary $(REPORTS)/discretization_npods.md --every $(OUTER_EVERY) > /dev/null
	@cat $(REPORTS)/discretization_mit.md $(REPORTS)/discretization_npods.md

$(BUILD)/tables/%.h5: configs/%.yaml $(STAGES)
	@mkdir -p $(SWEEPS) $(BUILD)/tables
	$(BIN)/pullbounds-sweep $< -o $(SWEEPS)/$*.sweep.h5
	$(BIN)/pullbounds-fit $< $(SWEEPS)/$*.sweep.h5 -o $@

# Figures under reports/: phase plot and object plot (MIT tri1, contact 3), Table I bars.
PLOT_OBJECT  ?= tri1
PLOT_CONTACT ?= 3
plots: report
	$(PYTHON) tools/plot_report.py --table tables/mit.h5 --object $(PLOT_OBJECT) --contact $(PLOT_CONTACT) \
	  --table1 $(REPORTS)/table1.csv --out-dir $(REPORTS)

# The tabletop pulling experiment in simulation (docs/theory.md §7): 80 seeded
# start/goal pairs, plans over all 8 contacts, executed with random
# distributions of the fraction-0.25 class; reports/pulling.json + figure.
# The shipped table's fits dominate the outer cells of the continuous plate
# (fit.dominate: outer); the same trials are run on a table built here with
# fits that dominate the inner cells only (build/tables/acrylic_inner.h5,
# ~45 s), and both final widths are printed (reports/inner_cells/).
# The main run is also closed loop (an observation every 10 segments, error
# <= 0.5 deg: pulling.json's closed_loop block); reports/tolerance/ repeats the
# trials with plans that must prove |theta - goal| <= 1 deg.
EXPERIMENT_TRIALS ?= 80
ACRYLIC_INNER := $(BUILD)/tables/acrylic_inner.h5
$(BUILD)/configs/acrylic_inner.yaml: configs/acrylic.yaml
	@mkdir -p $(BUILD)/configs
	sed 's/dominate: outer/dominate: inner_cells/' $< > $@
$(ACRYLIC_INNER): $(BUILD)/configs/acrylic_inner.yaml $(STAGES)
	@mkdir -p $(SWEEPS) $(BUILD)/tables
	$(BIN)/pullbounds-sweep $< -o $(SWEEPS)/acrylic_inner.sweep.h5
	$(BIN)/pullbounds-fit $< $(SWEEPS)/acrylic_inner.sweep.h5 -o $@
experiment: build
	@$(MAKE) --no-print-directory $(ACRYLIC_INNER)
	$(BIN)/pullbounds-experiment --table tables/acrylic.h5 --class fraction:0.25 --trials $(EXPERIMENT_TRIALS) \
	  --seed 2017 --workspace 0.91,0.61 --feedback-every 10 --sensor-noise-deg 0.5 --out-dir $(REPORTS)
	$(BIN)/pullbounds-experiment --table tables/acrylic.h5 --class fraction:0.25 --trials $(EXPERIMENT_TRIALS) \
	  --seed 2017 --workspace 0.91,0.61 --goal-tolerance-deg 1 --out-dir $(REPORTS)/tolerance
	$(BIN)/pullbounds-experiment --table $(ACRYLIC_INNER) --class fraction:0.25 --trials $(EXPERIMENT_TRIALS) \
	  --seed 2017 --workspace 0.91,0.61 --out-dir $(REPORTS)/inner_cells
	$(PYTHON) tools/plot_pulling.py --table tables/acrylic.h5 --dir $(REPORTS) -o $(REPORTS)/pulling_trial.png
	@$(PYTHON) -c 'import json; \
	  o, i = (json.load(open(p))["final_width_deg"] for p in ("$(REPORTS)/pulling.json", "$(REPORTS)/inner_cells/pulling.json")); \
	  print("final guaranteed width, deg (mean / max): outer-dominated table %.2f / %.2f, inner-only %.2f / %.2f" % (o["mean"], o["max"], i["mean"], i["max"])); \
	  c = json.load(open("$(REPORTS)/pulling.json"))["closed_loop"]; t = json.load(open("$(REPORTS)/tolerance/pulling.json")); \
	  print("closed loop (K = 10, S = 0.5 deg): final width %.2f deg mean; goal tolerance 1 deg proven on %d of %d trials" % (c["final_width_deg_mean"], t["goal_tolerance"]["within"], t["trials"]))'

# Pulling among obstacles (docs/planning.md): 100 seeded scenes (a wall that
# forces a detour plus 0-5 obstacles; the acrylic plate and the MIT shapes),
# planned by pullbounds::clutter (the direct route, else SST over the
# certified bounds) and executed 20 times each with random and extreme
# distributions; reports/clutter.json and reports/clutter.png.
CLUTTER_SCENES ?= 100
experiment-clutter: build
	$(BIN)/pullbounds-clutter-experiment --table tables/acrylic.h5 --table tables/mit.h5 --scenes $(CLUTTER_SCENES) \
	  --seed 2027 --executions 20 --out-dir $(REPORTS)
	$(PYTHON) tools/plot_clutter.py $(REPORTS)/clutter_figure.json -o $(REPORTS)/clutter.png

# Each harness prints its table and a JSON line; the last line of `make bench`
# is all of them joined (one run, so ratios compare like with like).
bench: build
	set -o pipefail; $(BIN)/pullbounds-bench $(BENCH_FLAGS) | tee $(BUILD)/bench_solver.log
	set -o pipefail; $(BIN)/pullbounds-runtime-bench | tee $(BUILD)/bench_runtime.log
	set -o pipefail; PYTHONPATH=$(BUILD)/python $(PYTHON) bench/python_bench.py tables/acrylic.h5 | tee $(BUILD)/bench_python.log
	@$(PYTHON) bench/merge_json.py --out-dir $(REPORTS) $(BUILD)/bench_solver.log $(BUILD)/bench_runtime.log $(BUILD)/bench_python.log

# tools/slurm_sweep.sh + slurm_merge.sh under a private single-node Slurm on
# this machine (installs slurm-wlm and munge if missing; root), diffed against
# single-process runs. Not part of `make test` (it takes minutes).
cluster-test: build
	tools/install_deps.sh --slurm
	tools/cluster_test.sh $(BUILD) $(CLUSTER_TIMEOUT)

# AddressSanitizer + UndefinedBehaviorSanitizer (any finding stops the run)
# in their own build folder, then the unit tests there. The MIT comparison
# runs at 1 rho per contact (ASan makes the reference solver ~3x slower); the
# cmake-export consumer is left out (it links the installed runtime without
# the sanitizer runtime). tests/lsan_suppressions.txt lists the leaks inside
# third-party libraries that LeakSanitizer may ignore, each with its reason.
SAN_BUILD ?= build-sanitize
SAN_FLAGS := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
sanitize: deps
	@mkdir -p $(SAN_BUILD) && cmake -S . -B $(SAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCMAKE_CXX_FLAGS="$(SAN_FLAGS)" -DCMAKE_EXE_LINKER_FLAGS="$(SAN_FLAGS)" \
	  -DCMAKE_SHARED_LINKER_FLAGS="$(SAN_FLAGS)" > $(SAN_BUILD)/configure.log 2>&1 || \
	  { cat $(SAN_BUILD)/configure.log; exit 1; }
	@cmake --build $(SAN_BUILD) -j$(JOBS)
	cd $(SAN_BUILD) && ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:abort_on_error=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan_suppressions.txt:print_suppressions=0 \
	  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 PULLBOUNDS_VERIFY_RHO=1 PULLBOUNDS_HOSTILE_TIMEOUT=180 \
	  ctest --output-on-failure -j$(JOBS) --timeout 1800 -E '^(cmake_export_consumer|examples|python_package)$$'

# The API reference (Doxygen, public headers; warnings are errors), the Python
# reference (pydoc; a missing docstring is an error) and the man pages
# (help2man, built with the binaries once help2man is installed), under
# build/docs and build/man; docs/cli.md checked against every --help.
VERSION := $(shell grep -m1 -o 'pullbounds VERSION [0-9.]*' CMakeLists.txt | cut -d' ' -f3)
docs: deps
	@tools/install_deps.sh --docs
	@$(MAKE) --no-print-directory build
	rm -rf $(BUILD)/docs && mkdir -p $(BUILD)/docs
	PULLBOUNDS_VERSION=$(VERSION) PULLBOUNDS_DOCS_OUT=$(BUILD)/docs doxygen docs/Doxyfile
	PYTHONPATH=$(BUILD)/python $(PYTHON) tools/python_docs.py --html $(BUILD)/docs/python
	$(PYTHON) tools/cli_reference.py $(BIN) docs/cli.md --check
	@test -f $(BUILD)/man/pullbounds-query.1 || { echo "docs: no man pages in $(BUILD)/man (is help2man installed?)"; exit 1; }
	@echo "docs: $(BUILD)/docs/html/index.html, $(BUILD)/docs/python/pullbounds.html, $$(ls $(BUILD)/man | wc -l) man pages in $(BUILD)/man"

clean:
	rm -rf $(BUILD) $(SAN_BUILD)
