// `dfsr bench` and `dfsr merge` (issue 5: under construction).
#include "commands.hpp"
#include "dfsr/types.hpp"

namespace dfsr::apps {
int BenchCommand(const std::vector<std::string>&) { throw Error("bench: not built yet"); }
int MergeCommand(const std::vector<std::string>&) { throw Error("merge: not built yet"); }
}  // namespace dfsr::apps
