# thin runner around cmake/ctest and the lemca cli. see README.md.
BUILD ?= build
JOBS ?= $(shell nproc)
RUN ?= default
CONFIG ?=
EXECUTOR ?=
G ?=
LEMCA := $(BUILD)/lemca
RUN_DIR := artifacts/$(RUN)
CONFIG_FLAG := $(if $(CONFIG),--config $(CONFIG),)
DESIGN_FLAG := $(if $(D),--design $(D),)
# without G, lemca generation runs the config's `generations`.
GEN_FLAG := $(if $(G),--gen $(G),)
EXECUTOR_FLAG := $(if $(EXECUTOR),--executor $(EXECUTOR),)

.PHONY: deps build test test-fast bench generation grid stage report format format-check tidy clean

deps:
	bash scripts/install-deps.sh

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) --timeout 600

# the hermetic tests (ctest label fast: no child process, no training; tests/README.md), for
# the edit-compile-test loop. make test runs them too, with the [slow] ones.
test-fast: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) --timeout 600 -L fast

bench: build
	$(BUILD)/lemca_bench

generation: build
	$(LEMCA) generation --run $(RUN_DIR) $(GEN_FLAG) $(EXECUTOR_FLAG) $(CONFIG_FLAG)

# the paper's point-to-disk experiment grid (6 cells, 8 generations each): scripts/run_grid.sh.
grid: build
	LEMCA=$(LEMCA) bash scripts/run_grid.sh $(if $(filter command line,$(origin G)),$(G),8) $(EXECUTOR)

stage: build
	$(if $(S),,$(error make stage needs S=<stage> (select, propose, validate, synthesize, evaluate, summarize or survive), e.g. make stage S=evaluate RUN=smoke G=0))
	$(if $(G),,$(error make stage needs G=<generation>, e.g. make stage S=$(S) RUN=$(RUN) G=0))
	$(LEMCA) stage $(S) --run $(RUN_DIR) --gen $(G) $(DESIGN_FLAG)

report: build
	$(LEMCA) report $(RUN_DIR)

# every tracked c++ file against .clang-format (debian's clang-format): format rewrites them,
# format-check (ci) fails naming the files that differ.
CXX_SOURCES = git ls-files -z '*.h' '*.cc'
format:
	$(CXX_SOURCES) | xargs -0 clang-format -i

format-check:
	$(CXX_SOURCES) | xargs -0 clang-format --dry-run --Werror

# clang-tidy with .clang-tidy's checks over the build's compile_commands.json (every .cc the
# build compiles, with the headers it includes); some 7 minutes on 2 idle cores, so not in ci.
tidy: $(BUILD)/CMakeCache.txt
	run-clang-tidy -quiet -p $(BUILD) -j $(JOBS) '$(CURDIR)/(engine|jobs|tasks|tests)/'

clean:
	rm -rf $(BUILD)
