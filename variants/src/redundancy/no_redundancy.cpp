#include "dfsr/variants/no_redundancy.hpp"

namespace dfsr::variants {

bool NoRedundancy::DoContains(const Piece&, const Piece&) const { return false; }

}  // namespace dfsr::variants
