# rvmedial top-level driver. `make` installs missing Debian packages and builds,
# `make test` runs every test, `make demo` runs the pipeline on the bundled heart.
BUILD ?= build
JOBS  ?= $(shell nproc)
DEMO_OUT ?= demo-output

.PHONY: all deps build test test-fast asan-build test-asan fuzz demo bench format clean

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

# AddressSanitizer and UndefinedBehaviorSanitizer (gcc, its own build folder): the unit tests
# and a sample of the end-to-end ones (two heart phases each way and the whole-cycle run).
# The folder is compiled with AFL++'s afl-g++ (gcc with coverage instrumentation, inert outside
# afl-fuzz), so that the same build serves `make fuzz`.
ASAN_BUILD ?= build-asan
ASAN_ENV = ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1 RVMEDIAL_LIBRARY_MESSAGES=1
asan-build:
	@bash scripts/install-deps.sh sanitizers
	@CC=afl-gcc CXX=afl-g++ AFL_QUIET=1 cmake -S . -B $(ASAN_BUILD) \
		-DCMAKE_BUILD_TYPE=RelWithDebInfo -DRVMEDIAL_SANITIZE=ON -DRVMEDIAL_FUZZ=ON \
		-DRVMEDIAL_BUILD_BENCHMARKS=OFF -DRVMEDIAL_PYTHON=OFF >/dev/null
	@AFL_QUIET=1 cmake --build $(ASAN_BUILD) -j $(JOBS)

test-asan: asan-build
	cd $(ASAN_BUILD) && $(ASAN_ENV) ctest --output-on-failure -j $(JOBS) -LE e2e
	cd $(ASAN_BUILD) && $(ASAN_ENV) ctest --output-on-failure -j $(JOBS) -L e2e \
		-R '(FromLabels|FromMeshes)/(0|12)$$|HeartSeries.*labels|HeartReport'

# AFL++ on the mesh and image readers, FUZZ_SECONDS each (default 600, both at once), in the
# sanitizer build; the minimised corpus goes to fuzz/corpus/ (tests/io/test_fuzz_corpus.cpp).
fuzz: asan-build
	ASAN_BUILD=$(ASAN_BUILD) bash scripts/fuzz.sh

demo: build
	$(BUILD)/rvmedial run examples/biv-me-patient1/labels_0p39x0p39x5mm -o $(DEMO_OUT)
	@echo "demo: outputs in $(DEMO_OUT)/ (open $(DEMO_OUT)/phase_000/surface.vtp in ParaView or 3D Slicer)"

bench: build
	bash scripts/bench-surface.sh
	bash scripts/bench-medial.sh
	bash scripts/bench-sequence.sh
	bash scripts/bench-stability.sh

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD) $(DEMO_OUT)
