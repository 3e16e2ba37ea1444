// `dfsr report` (issue 5: under construction).
#include "commands.hpp"
#include "dfsr/types.hpp"

namespace dfsr::apps {
int ReportCommand(const std::vector<std::string>&) { throw Error("report: not built yet"); }
}  // namespace dfsr::apps
