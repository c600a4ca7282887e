# Thin wrapper: `make demo` and `make test` install Debian dependencies when missing,
# configure a Release build, build with all cores and run.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

.PHONY: deps configure build demo test test-sanitize clean

deps:
	@./scripts/install-deps.sh

configure: deps
	@if [ ! -f $(BUILD)/CMakeCache.txt ]; then cmake -S . -B $(BUILD) -G Ninja $(CMAKE_FLAGS); fi

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

demo: build
	@./scripts/demo.sh $(BUILD)

# The suite, then the sanitizer subset below (SANITIZE=0 leaves it out).
SANITIZE ?= 1
test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)
	@if [ "$(SANITIZE)" = 1 ]; then $(MAKE) --no-print-directory test-sanitize; fi

# The suite built with AddressSanitizer and UndefinedBehaviorSanitizer in its own folder
# (leaks not checked: OpenCASCADE keeps its allocations to the end), at -O1 with line tables
# only (-g1: stack traces name file and line, the build stays cheap). SANITIZE_SKIP: a ctest
# regex of tests left out; by default the CalculiX-driven sif and growth tests and the corpus
# parts' volume meshes, which take most of the suite's time and ten times as long under ASan.
SANITIZE_BUILD ?= build-sanitize
SANITIZE_SKIP ?= ^(Grow|Sif)\.|RemeshedCorpusPartsVolumeMesh
test-sanitize: deps
	@if [ ! -f $(SANITIZE_BUILD)/CMakeCache.txt ]; then \
	  cmake -S . -B $(SANITIZE_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release \
	    "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -g1 -DNDEBUG" -DCRACKMESH_SANITIZE=ON; fi
	@cmake --build $(SANITIZE_BUILD) -j $(JOBS)
	@cd $(SANITIZE_BUILD) && ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --output-on-failure -j $(JOBS) -E '$(SANITIZE_SKIP)'

clean:
	rm -rf $(BUILD) $(SANITIZE_BUILD) out
