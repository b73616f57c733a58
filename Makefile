# rvmedial top-level driver. `make` installs missing Debian packages and builds,
# `make test` runs every test, `make demo` runs the pipeline on the bundled heart.
BUILD ?= build
JOBS  ?= $(shell nproc)
DEMO_OUT ?= demo-output

.PHONY: all deps build test test-fast demo bench format clean

all: build

deps:
	@bash scripts/install-deps.sh

build: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release >/dev/null
	@cmake --build $(BUILD) -j $(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# Unit tests only (skips the end-to-end cases labelled "e2e").
test-fast: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -LE e2e

demo: build
	$(BUILD)/rvmedial run examples/biv-me-patient1/labels_0p39x0p39x5mm -o $(DEMO_OUT)
	@echo "demo: outputs in $(DEMO_OUT)/ (open $(DEMO_OUT)/phase_000/surface.vtp in ParaView or 3D Slicer)"

bench: build
	bash scripts/bench-surface.sh
	bash scripts/bench-medial.sh
	bash scripts/bench-sequence.sh

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD) $(DEMO_OUT)
