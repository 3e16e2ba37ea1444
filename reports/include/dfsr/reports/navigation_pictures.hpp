// The navigation part of `dfsr report`'s pictures: for the blocked-path trial of each cell
// (every kept replan) and a few random trials (one replan each: the last before a collision,
// else the first), the flight through its corridor before and after the replan, top-down
// (viz/corridor_figure.hpp), as PNG files.
#pragma once

#include <string>
#include <vector>

#include "dfsr/reports/navigation_record.hpp"

namespace dfsr::reports {

struct NavigationPicture {
  std::string path;     ///< The PNG written.
  std::string caption;  ///< What it shows (one paragraph).
  int width = 0, height = 0;
};

struct NavigationPictureOptions {
  int random_per_cell = 3;  ///< Random trials drawn per cell (those with a collision first).
  int panel_width = 720;    ///< Pixels per panel.
};

/// Writes the pictures into `dir` (created if missing) and says what each shows. Trials
/// without pictures are passed over; none at all writes nothing. Throws dfsr::Error if a
/// picture cannot be drawn (a corridor row set that is unbounded) or written.
std::vector<NavigationPicture> WriteNavigationPictures(
    const std::vector<NavigationTrialRecord>& trials, const std::string& dir,
    const NavigationPictureOptions& options = {});

}  // namespace dfsr::reports
