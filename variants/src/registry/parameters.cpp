#include "dfsr/variants/parameters.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "dfsr/geometry/types.hpp"

namespace dfsr::variants {
namespace {

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

bool ParseDouble(const std::string& s, double& out) {
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0' && std::isfinite(out);
}

bool ParseInt(const std::string& s, long& out) {
  const auto* b = s.data();
  const auto* e = s.data() + s.size();
  auto r = std::from_chars(b, e, out);
  return r.ec == std::errc{} && r.ptr == e;
}

}  // namespace

ParamDecl ParamDecl::Double(std::string key, double def, double lo, double hi, std::string doc) {
  return {std::move(key), Type::kDouble, Num(def), lo, hi, {}, std::move(doc)};
}
ParamDecl ParamDecl::Int(std::string key, long def, long lo, long hi, std::string doc) {
  return {std::move(key),          Type::kInt, std::to_string(def), static_cast<double>(lo),
          static_cast<double>(hi), {},         std::move(doc)};
}
ParamDecl ParamDecl::Bool(std::string key, bool def, std::string doc) {
  return {std::move(key), Type::kBool, def ? "true" : "false", 0, 1, {}, std::move(doc)};
}
ParamDecl ParamDecl::Choice(std::string key, std::string def, std::vector<std::string> choices,
                            std::string doc) {
  return {std::move(key), Type::kChoice, std::move(def), 0, 0, std::move(choices), std::move(doc)};
}

std::string ParamDecl::Describe() const {
  std::string s = key + ": ";
  switch (type) {
    case Type::kDouble:
      s += "real in [" + Num(min) + ", " + Num(max) + "]";
      break;
    case Type::kInt:
      s += "integer in [" + Num(min) + ", " + Num(max) + "]";
      break;
    case Type::kBool:
      s += "true|false";
      break;
    case Type::kChoice: {
      s += "one of {";
      for (std::size_t i = 0; i < choices.size(); ++i) s += (i ? ", " : "") + choices[i];
      s += "}";
      break;
    }
  }
  return s + ", default " + default_value + " - " + doc;
}

ParamValues::ParamValues(const std::string& variant, const std::vector<ParamDecl>& decls,
                         const std::map<std::string, std::string>& given)
    : variant_(variant) {
  auto valid_keys = [&] {
    std::string s;
    for (const auto& d : decls) s += "\n  " + d.Describe();
    return s.empty() ? std::string(" (it takes no parameters)") : ":" + s;
  };
  for (const auto& [k, v] : given) {
    bool known = false;
    for (const auto& d : decls) known = known || d.key == k;
    if (!known)
      throw Error("variant '" + variant + "': unknown parameter '" + k + "'; valid parameters" +
                  valid_keys());
  }
  for (const auto& d : decls) {
    auto it = given.find(d.key);
    const std::string value = it == given.end() ? d.default_value : it->second;
    const std::string where =
        "variant '" + variant + "': parameter " + d.Describe() + "; got '" + value + "'";
    switch (d.type) {
      case ParamDecl::Type::kDouble: {
        double x = 0;
        if (!ParseDouble(value, x) || x < d.min || x > d.max) throw Error(where);
        break;
      }
      case ParamDecl::Type::kInt: {
        long x = 0;
        if (!ParseInt(value, x) || static_cast<double>(x) < d.min || static_cast<double>(x) > d.max)
          throw Error(where);
        break;
      }
      case ParamDecl::Type::kBool:
        if (value != "true" && value != "false") throw Error(where);
        break;
      case ParamDecl::Type::kChoice: {
        bool ok = false;
        for (const auto& c : d.choices) ok = ok || c == value;
        if (!ok) throw Error(where);
        break;
      }
    }
    values_[d.key] = value;
  }
}

const std::string& ParamValues::Raw(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end())
    throw Error("variant '" + variant_ + "': no parameter '" + key + "' declared");
  return it->second;
}
double ParamValues::GetDouble(const std::string& key) const {
  return std::strtod(Raw(key).c_str(), nullptr);
}
long ParamValues::GetInt(const std::string& key) const {
  return std::strtol(Raw(key).c_str(), nullptr, 10);
}
bool ParamValues::GetBool(const std::string& key) const { return Raw(key) == "true"; }
const std::string& ParamValues::GetChoice(const std::string& key) const { return Raw(key); }

}  // namespace dfsr::variants
