#include "dfsr/variants/no_redundancy.hpp"

namespace dfsr::variants {

std::string NoRedundancy::spec() const { return "none"; }

bool NoRedundancy::DoContains(const Piece&, const Piece&) const { return false; }

}  // namespace dfsr::variants
