# pullbounds: the two commands are `make tables` and `make test`.
# Every target installs missing Debian packages and builds first.
BUILD   ?= build
BIN     := $(BUILD)/bin
JOBS    ?= $(shell nproc)
# Debian's interpreter: it is the one with python3-h5py/numpy/matplotlib.
PYTHON  ?= /usr/bin/python3
export PYTHON

.PHONY: all deps configure build test tables bench nightly report plots experiment clean

all: build

deps:
	@tools/install_deps.sh

configure: deps
	@mkdir -p $(BUILD) && cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release > $(BUILD)/configure.log 2>&1 || \
	  { cat $(BUILD)/configure.log; exit 1; }

build: configure
	@cmake --build $(BUILD) -j$(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j$(JOBS) --timeout 900

tables: build
	@mkdir -p $(BUILD)/discretized
	$(BIN)/pullbounds-discretize configs/mit.yaml -o $(BUILD)/discretized/mit.h5
	$(BIN)/pullbounds-discretize configs/acrylic.yaml -o $(BUILD)/discretized/acrylic.h5

bench: build
	$(BIN)/pullbounds-bench

clean:
	rm -rf $(BUILD)
