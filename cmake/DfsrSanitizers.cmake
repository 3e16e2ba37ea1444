# Sanitizer and fuzzing builds (Makefile: `make asan`, `make tsan`, `make fuzz`), each in a build
# tree of its own: instrumented objects must never mix with the Release build used for timings.
#   DFSR_SANITIZE  AddressSanitizer + UndefinedBehaviorSanitizer (gcc or clang)
#   DFSR_FUZZ      the same, plus libFuzzer's coverage instrumentation and the fuzz/ targets
#                  (clang only). The tests build in such a tree too: `make asan` and `make fuzz`
#                  share one (build-asan), so the libraries are compiled under ASan once.
#   DFSR_TSAN      ThreadSanitizer (gcc or clang; excludes the other two)
# DFSR_SANITIZER_FLAGS is what the build records in every result's context.
option(DFSR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DFSR_TSAN "Build with ThreadSanitizer (make tsan)" OFF)
option(DFSR_FUZZ "ASan + UBSan + libFuzzer coverage, and the fuzz/ targets (clang; make fuzz)" OFF)

set(DFSR_SANITIZER_FLAGS "")
set(DFSR_SANITIZER_LINK "")
if(DFSR_TSAN AND (DFSR_SANITIZE OR DFSR_FUZZ))
  message(FATAL_ERROR "DFSR_TSAN excludes DFSR_SANITIZE and DFSR_FUZZ (ThreadSanitizer cannot "
                      "share a process with AddressSanitizer): use separate build trees")
endif()
if(DFSR_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "DFSR_FUZZ needs clang (libFuzzer ships with clang's compiler-rt, Debian "
                      "package libclang-rt-14-dev): configure with -DCMAKE_CXX_COMPILER=clang++; "
                      "found ${CMAKE_CXX_COMPILER_ID}")
endif()

if(DFSR_SANITIZE OR DFSR_FUZZ)
  # Undefined behaviour aborts (no recovery), so a test or a fuzzer sees it as a failure.
  set(DFSR_SANITIZER_LINK -fsanitize=address,undefined)
  set(DFSR_SANITIZER_FLAGS ${DFSR_SANITIZER_LINK} -fno-omit-frame-pointer
                           -fno-sanitize-recover=undefined)
elseif(DFSR_TSAN)
  set(DFSR_SANITIZER_LINK -fsanitize=thread)
  set(DFSR_SANITIZER_FLAGS ${DFSR_SANITIZER_LINK} -fno-omit-frame-pointer)
endif()
if(DFSR_SANITIZER_FLAGS)
  add_compile_options(${DFSR_SANITIZER_FLAGS})
  add_link_options(${DFSR_SANITIZER_LINK})
endif()
if(DFSR_FUZZ)
  # Coverage instrumentation everywhere; only the fuzz targets link libFuzzer's main
  # (fuzz/CMakeLists.txt adds -fsanitize=fuzzer to them).
  add_compile_options(-fsanitize=fuzzer-no-link)
  list(APPEND DFSR_SANITIZER_FLAGS -fsanitize=fuzzer-no-link)
endif()
list(JOIN DFSR_SANITIZER_FLAGS " " DFSR_SANITIZER_FLAGS)
