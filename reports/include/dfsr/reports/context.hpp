// Build and machine facts recorded with every result (DESIGN.md section 9).
#pragma once

#include "dfsr/reports/run_record.hpp"

namespace dfsr::reports {

/// Captures the context of this process now: git commit of the source tree (the tree this
/// binary was configured from, "-dirty" if it has changes, "unknown" without git), compiler
/// and build flags (fixed at compile time), CPU model, UTC date and host name.
/// `threads` is the worker thread count of the run; 0 means std::thread::hardware_concurrency.
/// Throws dfsr::Error for a negative count.
RunContext CaptureContext(int threads);

}  // namespace dfsr::reports
