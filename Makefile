# Convenience front end over CMake. `make paper` reproduces the paper's tables; `make test` is
# what CI runs (after `make format-check`); `make check` is the quick loop while editing.
# Everything real lives in CMakeLists.txt; this file only sequences the steps.

BUILD_DIR  ?= build
ASAN_DIR   ?= build-asan
BUILD_TYPE ?= Release
JOBS       ?= $(shell nproc)
CMAKE_ARGS ?=
PAPER_ARGS ?=
# Per-test default; gtest_discover_tests sets its own TIMEOUT property, which wins.
CTEST_ARGS ?= --output-on-failure -j2 --timeout 1800

CLANG_FORMAT ?= clang-format
CLANG_TIDY   ?= clang-tidy
TIDY_FLAGS   ?= --quiet

# The quick loop: the unit and oracle tests that are neither slow nor integration tests (labels:
# tests/CMakeLists.txt), and only the executables they need.
CHECK_TARGETS ?= dfsr_unit_tests dfsr_oracle_tests dfsr_cgal_tests
CHECK_LABELS  ?= -L 'unit|oracle' -LE 'slow|integration'

# The project's own sources (never build trees or third-party code).
SOURCE_DIRS  := kernel variants bench datasets reports tests apps
FORMAT_FILES  = $(shell find $(SOURCE_DIRS) -type f \( -name '*.cpp' -o -name '*.hpp' \) 2>/dev/null | sort)
# Every translation unit (compile_commands.json has them all); headers are checked through them.
TIDY_FILES   ?= $(shell find $(SOURCE_DIRS) -type f -name '*.cpp' 2>/dev/null | sort)

# The soak (not in `make test`): SOAK_EVENTS obstacle events on cluster, oracles sampled, RSS
# growth after the warm-up bounded; then the same run under LeakSanitizer (dfsr_soak_lsan, the
# Release objects with LSan's runtime linked in), which fails at exit if anything leaked.
SOAK_EVENTS      ?= 100000
SOAK_LSAN_EVENTS ?= $(SOAK_EVENTS)
SOAK_ARGS        ?=

.PHONY: all deps configure build paper test check asan soak format format-check tidy clean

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

test: build
	ctest --test-dir $(BUILD_DIR) $(CTEST_ARGS)

check: configure
	cmake --build $(BUILD_DIR) -j$(JOBS) --target $(CHECK_TARGETS)
	ctest --test-dir $(BUILD_DIR) $(CTEST_ARGS) $(CHECK_LABELS)

# Separate tree: sanitizer objects must never mix with the Release build used for timings.
asan: deps
	cmake -S . -B $(ASAN_DIR) -DDFSR_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo $(CMAKE_ARGS)
	cmake --build $(ASAN_DIR) -j$(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --test-dir $(ASAN_DIR) $(CTEST_ARGS)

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
	rm -rf $(BUILD_DIR) $(ASAN_DIR)
