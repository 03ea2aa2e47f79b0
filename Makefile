# mobshift — top-level wrapper around CMake.
#   make demo    install what is missing, build the CLI, run the main demo (build log to a file)
#   make test    install what is missing, build, run the whole suite, then again under ASan+UBSan
#   make check   build and run the suite (no install, no sanitizers): the quick loop
#   make asan    the suite under AddressSanitizer + UndefinedBehaviorSanitizer
#   make bench   build bench/ optimised and print one line per figure
#   make fuzz    short libFuzzer runs of every parser on its committed corpus
#   make mpi     the CLI built with Open MPI, its plan tests (2 and 3 ranks = 1 process)
JOBS   ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE  ?= cmake
BUILD  ?= build
ASAN   ?= build-asan
BENCH  ?= build-bench
FUZZ   ?= build-fuzz
MPI    ?= build-mpi
CTEST_FLAGS ?= --output-on-failure -j $(JOBS)

.PHONY: all deps build check test asan bench demo fuzz mpi clean format

all: build

deps:
	@bash scripts/deps.sh

$(BUILD)/CMakeCache.txt:
	$(CMAKE) -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo

build: $(BUILD)/CMakeCache.txt
	$(CMAKE) --build $(BUILD) -j $(JOBS)

check: build
	cd $(BUILD) && ctest $(CTEST_FLAGS)

asan: deps
	$(CMAKE) -S . -B $(ASAN) -DCMAKE_BUILD_TYPE=Debug -DMS_SANITIZE=ON
	$(CMAKE) --build $(ASAN) -j $(JOBS)
	cd $(ASAN) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ctest $(CTEST_FLAGS)

# The fuzz runs come first so the suite's CTest summary closes the output.
test: deps
	$(MAKE) fuzz
	$(MAKE) check
	$(MAKE) mpi
	$(MAKE) asan

# The MPI variant differs in the CLI only: build that target and run the plan tests
# that use it (about a minute on 2 cores, most of it the library build).
mpi: deps
	$(CMAKE) -S . -B $(MPI) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMS_WITH_MPI=ON
	$(CMAKE) --build $(MPI) -j $(JOBS) --target mobshift_cli
	cd $(MPI) && ctest $(CTEST_FLAGS) -R '^cli_plan_(mpi|shard)$$'

bench: deps
	$(CMAKE) -S . -B $(BENCH) -DCMAKE_BUILD_TYPE=Release -DMS_BUILD_BENCH=ON
	$(CMAKE) --build $(BENCH) -j $(JOBS)
	$(CMAKE) --build $(BENCH) --target run-bench

fuzz: deps
	CC=clang $(CMAKE) -S . -B $(FUZZ) -DCMAKE_BUILD_TYPE=Debug -DMS_FUZZ=ON
	$(CMAKE) --build $(FUZZ) -j $(JOBS)
	$(CMAKE) --build $(FUZZ) --target run-fuzz

# The demo builds only what it runs (the CLI and the kernel example, not the tests) and
# shows its own output: the build's goes to $(DEMO_LOG), printed if the build fails; the
# build tool's progress lines around the demo's commands are left out (and make's
# "Entering directory" lines: the demo runs as if make had not started it).
DEMO_LOG = $(BUILD)/demo-build.log
demo: deps
	@mkdir -p $(BUILD)
	@echo "make demo: building the CLI and the kernel example (log: $(DEMO_LOG))"
	@{ test -f $(BUILD)/CMakeCache.txt || $(CMAKE) -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo; } \
	  > $(DEMO_LOG) 2>&1 && $(CMAKE) --build $(BUILD) -j $(JOBS) --target kernel_demo mobshift_cli \
	  >> $(DEMO_LOG) 2>&1 || { cat $(DEMO_LOG); echo "make demo: the build failed (log: $(DEMO_LOG))" >&2; exit 1; }
	@env -u MAKEFLAGS -u MAKELEVEL bash -o pipefail -c '$(CMAKE) --build $(BUILD) --target run-demo 2>&1 \
	  | grep -Ev "^\[ *[0-9]+%\] (Built target|Build information)|^\[[0-9]+/[0-9]+\] "'

format:
	clang-format -i $$(git ls-files '*.c' '*.h')

clean:
	rm -rf $(BUILD) $(ASAN) $(BENCH) $(FUZZ) $(MPI)
