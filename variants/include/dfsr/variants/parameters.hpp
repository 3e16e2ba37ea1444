// Declared, typed variant parameters with defaults, ranges and one-line docs (OMPL-style).
#pragma once

#include <map>
#include <string>
#include <vector>

namespace dfsr::variants {

struct ParamDecl {
  enum class Type { kInt, kDouble, kBool, kChoice };
  std::string key;
  Type type = Type::kDouble;
  std::string default_value;
  double min = 0.0, max = 0.0;       ///< Inclusive range for kInt / kDouble.
  std::vector<std::string> choices;  ///< For kChoice.
  std::string doc;                   ///< One line, with units.

  static ParamDecl Double(std::string key, double def, double lo, double hi, std::string doc);
  static ParamDecl Int(std::string key, long def, long lo, long hi, std::string doc);
  static ParamDecl Bool(std::string key, bool def, std::string doc);
  static ParamDecl Choice(std::string key, std::string def, std::vector<std::string> choices,
                          std::string doc);
  std::string Describe() const;  ///< "key: type in [lo, hi], default v - doc".
};

/// Parameter values after validation against the declarations: every declared key present.
class ParamValues {
 public:
  /// Validates `given` against `decls`: unknown keys, bad types and out-of-range values throw
  /// dfsr::Error listing what is valid. Missing keys take their defaults.
  ParamValues(const std::string& variant, const std::vector<ParamDecl>& decls,
              const std::map<std::string, std::string>& given);
  double GetDouble(const std::string& key) const;
  long GetInt(const std::string& key) const;
  bool GetBool(const std::string& key) const;
  const std::string& GetChoice(const std::string& key) const;
  /// All values (defaults included), for the canonical spec of a created variant.
  const std::map<std::string, std::string>& all() const { return values_; }

 private:
  const std::string& Raw(const std::string& key) const;
  std::string variant_;
  std::map<std::string, std::string> values_;
};

}  // namespace dfsr::variants
