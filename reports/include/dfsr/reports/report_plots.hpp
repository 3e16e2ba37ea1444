// The report's plots: reports/plots/plot.py (python3 + matplotlib, Agg backend) reads the
// results database and writes PNG and SVG files. This runs it as a child process.
#pragma once

#include <string>
#include <vector>

namespace dfsr::reports {

struct Plot {
  std::string name;     ///< File stem: DIR/<name>.png and DIR/<name>.svg.
  std::string caption;  ///< One line.
};

struct PlotRun {
  bool ok = false;
  std::vector<Plot> plots;  ///< What the script wrote (its manifest), when ok.
  std::string message;      ///< Why not, when !ok (no python3/matplotlib, script failed).
};

/// The plot script: $DFSR_PLOT_SCRIPT if set, else reports/plots/plot.py of the source tree.
std::string PlotScriptPath();

/// A python3 that imports matplotlib: $DFSR_PYTHON if set, else /usr/bin/python3 (Debian's,
/// where python3-matplotlib installs) or python3 on PATH. Empty if none does.
std::string FindPlotPython();

/// Runs `python3 plot.py DB OUT_DIR [--where EXPR]`, which writes the plots and
/// OUT_DIR/plots.json (the manifest: [{"name", "caption"}...]).
PlotRun RunPlots(const std::string& db_path, const std::string& where, const std::string& out_dir);

}  // namespace dfsr::reports
