# Code generation (docs/MEASUREMENTS.md, "2026-12-24 (session 21): compiler flags"). Nothing here
# may change a floating-point result: the same source gives the same results on any x86-64
# machine (no -march, no -ffast-math), and the fingerprints and pinned hashes stay bit for bit.
#
# Everywhere:
#   -ffp-contract=off  never fuse a*b+c into one FMA. GCC's default (fast; clang's: on) fuses
#                      where the target has FMA (aarch64, x86-64 with -march=haswell), which
#                      rounds once instead of twice: results would depend on the machine. x86-64's
#                      baseline has no FMA, so there the code is the same instruction for instruction.
# The hot libraries (dfsr_geometry, dfsr_roadmap, dfsr_variants: dfsr_hot_code(target)):
#   -fno-math-errno    sqrt is the sqrtsd instruction, without the libm call that sets errno for a
#                      negative argument (nothing in dfsr reads errno); IEEE sqrt is correctly
#                      rounded, so the values are the same.
#   -fno-semantic-interposition  the libraries are static but compiled -fPIC
#                      (CMAKE_POSITION_INDEPENDENT_CODE), and PIC lets a shared library's global
#                      functions be replaced at load time, so GCC would neither inline nor clone
#                      them inside their own translation unit. Nothing interposes a static
#                      library's functions.
# Link-time optimisation was measured and left out: it moves the libraries' code generation into
# every executable's link (~25 of them in `make test`) for no CPU-clock gain.
set(DFSR_FP_FLAGS -ffp-contract=off)
set(DFSR_HOT_CODE_FLAGS -fno-math-errno -fno-semantic-interposition)
add_compile_options(${DFSR_FP_FLAGS})

function(dfsr_hot_code target)
  target_compile_options(${target} PRIVATE ${DFSR_HOT_CODE_FLAGS})
endfunction()
