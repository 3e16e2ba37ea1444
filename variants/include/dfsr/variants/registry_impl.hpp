// The member definitions of variants::Registry, for code that instantiates a registry of its
// own seam base (e.g. planning/'s navigation seams): include this in exactly one .cpp and
// instantiate explicitly (`template class dfsr::variants::Registry<MyBase>;`).
#pragma once

#include <sstream>

#include "dfsr/variants/registry.hpp"

namespace dfsr::variants {

template <class Base>
void Registry<Base>::Register(Entry e) {
  for (const auto& x : entries_)
    if (x.name == e.name)
      throw Error("registry '" + seam_ + "': '" + e.name + "' registered twice");
  entries_.push_back(std::move(e));
}

template <class Base>
std::vector<std::string> Registry<Base>::names() const {
  std::vector<std::string> out;
  for (const auto& e : entries_) out.push_back(e.name);
  return out;
}

template <class Base>
const typename Registry<Base>::Entry& Registry<Base>::Find(const std::string& name) const {
  for (const auto& e : entries_)
    if (e.name == name) return e;
  std::string valid;
  for (const auto& e : entries_) valid += (valid.empty() ? "" : ", ") + e.name;
  throw Error("unknown " + seam_ + " variant '" + name + "'; valid: " + valid);
}

template <class Base>
std::unique_ptr<Base> Registry<Base>::Create(const std::string& text) const {
  VariantSpec spec = VariantSpec::Parse(text);
  const Entry& e = Find(spec.name);
  const ParamValues values(spec.name, e.params, spec.params);
  std::unique_ptr<Base> variant = e.factory(values);
  spec.params = values.all();
  variant->StampSpec(spec.ToString());
  return variant;
}

template <class Base>
std::string Registry<Base>::Canonical(const std::string& text) const {
  VariantSpec spec = VariantSpec::Parse(text);
  const Entry& e = Find(spec.name);
  spec.params = ParamValues(spec.name, e.params, spec.params).all();
  return spec.ToString();
}

template <class Base>
Capabilities Registry<Base>::CapabilitiesOf(const std::string& text) const {
  const VariantSpec spec = VariantSpec::Parse(text);
  const Entry& e = Find(spec.name);
  if (!e.capabilities) return {};
  return e.capabilities(ParamValues(spec.name, e.params, spec.params));
}

/// Appends the `dfsr list-variants` block of one registry: "[seam]", then each name, summary
/// and declared parameter.
template <class Base>
void AppendDescription(std::ostringstream& s, const Registry<Base>& r) {
  s << "[" << r.seam() << "]\n";
  for (const auto& e : r.entries()) {
    s << "  " << e.name << " - " << e.summary << "\n";
    for (const auto& p : e.params) s << "      " << p.Describe() << "\n";
  }
}

}  // namespace dfsr::variants
