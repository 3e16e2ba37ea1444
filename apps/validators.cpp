#include "validators.hpp"

#include <cmath>
#include <sstream>
#include <utility>

#include "dfsr/geometry/types.hpp"

namespace dfsr::apps {

std::string JoinComma(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

CLI::Validator IntegerIn(long long lo, long long hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return {[lo, hi, range](std::string& text) {
            long long x = 0;
            if (!CLI::detail::lexical_cast(text, x) || x < lo || x > hi)
              return "expected an integer in " + range + ", got '" + text + "'";
            return std::string();
          },
          "in " + range};
}

CLI::Validator NumberIn(double lo, double hi, bool open_low) {
  std::ostringstream range;
  range << (open_low ? "(" : "[") << lo << ", " << hi << "]";
  return {[lo, hi, open_low, range = range.str()](std::string& text) {
            double x = 0.0;
            const bool ok = CLI::detail::lexical_cast(text, x) && std::isfinite(x) &&
                            (open_low ? x > lo : x >= lo) && x <= hi;
            if (!ok) return "expected a finite number in " + range + ", got '" + text + "'";
            return std::string();
          },
          "in " + range.str()};
}

CLI::Validator OneOf(const std::string& what, const std::vector<std::string>& names) {
  return {[what, names](std::string& text) {
            for (const std::string& n : names)
              if (text == n) return std::string();
            return "unknown " + what + " '" + text + "'; valid: " + JoinComma(names);
          },
          "one of " + JoinComma(names)};
}

CLI::Validator AcceptedBy(const std::string& description,
                          std::function<void(const std::string&)> check) {
  return {[check = std::move(check)](std::string& text) {
            try {
              check(text);
            } catch (const Error& e) {
              return std::string(e.what());
            }
            return std::string();
          },
          description};
}

}  // namespace dfsr::apps
