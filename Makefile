# Convenience front end over CMake. `make paper` reproduces the paper's tables; `make test` is
# what CI runs (after `make format-check`); `make check` is the quick loop while editing.
# Everything real lives in CMakeLists.txt; this file only sequences the steps.

BUILD_DIR  ?= build
ASAN_DIR   ?= build-asan
TSAN_DIR   ?= build-tsan
BUILD_TYPE ?= Release
JOBS       ?= $(shell nproc)
CMAKE_ARGS ?=
PAPER_ARGS ?=
# `make ablation`: bench/configs/ablation.json (152 cells) into ABLATION_DB, ABLATION_JOBS cells
# at a time, then its report (the table "what each idea buys" over faithful).
ABLATION_DB   ?= reports/out/ablation/results.db
ABLATION_JOBS ?= 2
# Per-test default; gtest_discover_tests sets its own TIMEOUT property, which wins.
CTEST_ARGS ?= --output-on-failure -j2 --timeout 1800

CLANG_FORMAT ?= clang-format
CLANG_TIDY   ?= clang-tidy
TIDY_FLAGS   ?= --quiet

# The quick loop: the unit and oracle tests that are neither slow nor integration tests (labels:
# tests/CMakeLists.txt), and only the executables they need.
CHECK_TARGETS ?= dfsr_unit_tests dfsr_thread_tests dfsr_oracle_tests dfsr_cgal_tests
CHECK_LABELS  ?= -L 'unit|oracle' -LE 'slow|integration'

# Sanitizer builds (cmake/DfsrSanitizers.cmake), each building only what it runs. Sanitized
# code runs 2-15x slower, so optimisation stays on (-O1: most of -O2's run speed at much less
# compile time); -g1 gives file:line in reports at a fraction of -g's cost.
SAN_BUILD_ARGS ?= -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO='-O1 -g1 -DNDEBUG' \
                  -DDFSR_BUILD_BENCH=OFF
# One tree serves `make asan` and `make fuzz`: clang with ASan + UBSan and libFuzzer's coverage
# instrumentation (DFSR_FUZZ), so CI compiles the libraries under ASan once, not twice.
ASAN_CONFIGURE = cmake -S . -B $(ASAN_DIR) -DDFSR_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ $(SAN_BUILD_ARGS) $(CMAKE_ARGS)
# ASan + UBSan + LeakSanitizer: every executable of `unit` and `oracle` tests that are neither
# slow nor integration tests (the quick loop's, planning, point clouds, pictures, hostile scenes).
# They need no library the quick loop's do not, so the extra cost is their own test files.
ASAN_TARGETS ?= $(CHECK_TARGETS) dfsr_planning_tests dfsr_point_cloud_tests dfsr_viz_tests \
                dfsr_hostile_tests
ASAN_LABELS  ?= $(CHECK_LABELS)
ASAN_ENV     ?= ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1 \
                UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
                LSAN_OPTIONS=suppressions=$(CURDIR)/scripts/sanitizers/lsan.supp:print_suppressions=0
# TSan (g++; its own tree): the `threads` label. The worker pool, the parallel polyhedronization
# and the parallel door LPs (dfsr_thread_tests: up to 4 threads on however many cores), and
# `dfsr bench --jobs 2` whose children run 4 threads each (cli.bench_threads). Three test files
# and the dfsr binary: the rest of the suite is not compiled under TSan.
TSAN_TARGETS ?= dfsr_thread_tests dfsr
TSAN_LABELS  ?= -L threads
TSAN_ENV     ?= TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1:suppressions=$(CURDIR)/scripts/sanitizers/tsan.supp
# Fuzzing (fuzz/README.md): every target (nine) for FUZZ_SECONDS; a crash fails. 7 s each is
# about a minute in all, CI's budget for it.
FUZZ_SECONDS ?= 7

# The project's own sources (never build trees or third-party code).
SOURCE_DIRS  := kernel variants bench datasets reports tests apps fuzz
FORMAT_FILES  = $(shell find $(SOURCE_DIRS) -type f \( -name '*.cpp' -o -name '*.hpp' \) 2>/dev/null | sort)
# Every translation unit (compile_commands.json has them all); headers are checked through them.
TIDY_FILES   ?= $(shell find $(SOURCE_DIRS) -type f -name '*.cpp' 2>/dev/null | sort)

# The soak (not in `make test`): SOAK_EVENTS obstacle events on cluster, oracles sampled, RSS
# growth after the warm-up bounded; then the same run under LeakSanitizer (dfsr_soak_lsan, the
# Release objects with LSan's runtime linked in), which fails at exit if anything leaked.
SOAK_EVENTS      ?= 100000
SOAK_LSAN_EVENTS ?= $(SOAK_EVENTS)
SOAK_ARGS        ?=

.PHONY: all deps configure build paper ablation test test-full check asan tsan fuzz soak format format-check tidy clean

all: build

deps:
	scripts/install-deps.sh

# Re-running cmake on an existing tree is cheap and picks up changed options.
configure: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(CMAKE_ARGS)

build: configure
	cmake --build $(BUILD_DIR) -j$(JOBS)

# Writes reports/out/paper/: paper.md, results.jsonl, results.db and report/ (the same report
# `dfsr report reports/out/paper/results.db` gives: Markdown, LaTeX, CSV and plots).
paper: build
	$(BUILD_DIR)/apps/dfsr paper $(PAPER_ARGS)

# Stored cells are skipped (rerun with a fresh ABLATION_DB after changing the code). Exit 3 of
# `dfsr bench` (some cell's checks failed; the cloud query's known misses are such a finding)
# still writes the report, whose checks columns show them; an error (exit 2) stops here.
ablation: build
	$(BUILD_DIR)/apps/dfsr bench bench/configs/ablation.json --jobs $(ABLATION_JOBS) --db $(ABLATION_DB) || [ $$? -eq 3 ]
	$(BUILD_DIR)/apps/dfsr report $(ABLATION_DB) --reference faithful --title "dfsr: what each idea buys (ablation)"

# Everything but the `full` label (the full scenarios checked after every event: test-full).
test: build
	ctest --test-dir $(BUILD_DIR) $(CTEST_ARGS) -LE full

test-full: build
	ctest --test-dir $(BUILD_DIR) $(CTEST_ARGS) -L full

check: configure
	cmake --build $(BUILD_DIR) -j$(JOBS) --target $(CHECK_TARGETS)
	ctest --test-dir $(BUILD_DIR) $(CTEST_ARGS) $(CHECK_LABELS)

# Separate trees: sanitizer objects must never mix with the Release build used for timings.
asan: deps
	$(ASAN_CONFIGURE)
	cmake --build $(ASAN_DIR) -j$(JOBS) --target $(ASAN_TARGETS)
	$(ASAN_ENV) ctest --test-dir $(ASAN_DIR) $(CTEST_ARGS) $(ASAN_LABELS)

tsan: deps
	cmake -S . -B $(TSAN_DIR) -DDFSR_TSAN=ON $(SAN_BUILD_ARGS) $(CMAKE_ARGS)
	cmake --build $(TSAN_DIR) -j$(JOBS) --target $(TSAN_TARGETS)
	$(TSAN_ENV) ctest --test-dir $(TSAN_DIR) $(CTEST_ARGS) $(TSAN_LABELS)

# libFuzzer ships with clang (libclang-rt-14-dev); only the fuzz targets and their libraries.
fuzz: deps
	$(ASAN_CONFIGURE)
	cmake --build $(ASAN_DIR) -j$(JOBS) --target dfsr_fuzzers
	fuzz/run.sh $(ASAN_DIR) $(FUZZ_SECONDS)

soak: configure
	cmake --build $(BUILD_DIR) -j$(JOBS) --target dfsr_soak dfsr_soak_lsan
	$(BUILD_DIR)/bench/dfsr_soak --events $(SOAK_EVENTS) $(SOAK_ARGS)
	LSAN_OPTIONS=exitcode=23 $(BUILD_DIR)/bench/dfsr_soak_lsan --events $(SOAK_LSAN_EVENTS) $(SOAK_ARGS)

format:
	$(CLANG_FORMAT) -i $(FORMAT_FILES)

# Fails naming every file `make format` would change (CI runs it before `make test`).
format-check: deps
	$(CLANG_FORMAT) --dry-run -Werror $(FORMAT_FILES)

# Needs compile_commands.json, which the configure step exports. One clang-tidy per file on
# $(JOBS) processes; the CGAL translation units take a minute each. A developer target, not CI.
tidy: configure
	$(if $(strip $(TIDY_FILES)),printf '%s\n' $(TIDY_FILES) | xargs -P$(JOBS) -n1 $(CLANG_TIDY) -p $(BUILD_DIR) $(TIDY_FLAGS),@echo "tidy: no files")

clean:
	rm -rf $(BUILD_DIR) $(ASAN_DIR) $(TSAN_DIR)
