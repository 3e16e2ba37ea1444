#include "dfsr/variants/spec.hpp"

#include <cctype>

#include "dfsr/geometry/types.hpp"

namespace dfsr::variants {
namespace {

std::string Trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

bool IsIdentifier(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') return false;
  return true;
}

}  // namespace

VariantSpec VariantSpec::Parse(const std::string& text) {
  const std::string t = Trim(text);
  VariantSpec spec;
  const std::size_t open = t.find('(');
  spec.name = Trim(t.substr(0, open));
  if (!IsIdentifier(spec.name))
    throw Error("variant spec '" + text +
                "': expected a name such as rils or segment_tree(leaf=8)");
  if (open == std::string::npos) return spec;
  if (t.back() != ')') throw Error("variant spec '" + text + "': missing ')' at the end");
  const std::string body = t.substr(open + 1, t.size() - open - 2);
  if (Trim(body).empty()) return spec;
  std::size_t pos = 0;
  while (pos <= body.size()) {
    const std::size_t comma = body.find(',', pos);
    const std::string item =
        body.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos)
      throw Error("variant spec '" + text + "': parameter '" + Trim(item) + "' needs key=value");
    const std::string key = Trim(item.substr(0, eq));
    const std::string value = Trim(item.substr(eq + 1));
    if (!IsIdentifier(key) || value.empty())
      throw Error("variant spec '" + text + "': bad parameter '" + Trim(item) + "'");
    if (!spec.params.emplace(key, value).second)
      throw Error("variant spec '" + text + "': parameter '" + key + "' given twice");
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return spec;
}

std::string VariantSpec::ToString() const {
  if (params.empty()) return name;
  std::string s = name + "(";
  bool first = true;
  for (const auto& [k, v] : params) {
    if (!first) s += ",";
    s += k + "=" + v;
    first = false;
  }
  return s + ")";
}

}  // namespace dfsr::variants
