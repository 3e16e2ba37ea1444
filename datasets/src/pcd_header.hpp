// Checks that a PCD file's header is honest about its data, before Open3D decodes it.
#pragma once

#include <string>

namespace dfsr::datasets::detail {

/// Parses the header of the PCD file at `path` and checks it against the data: FIELDS has x, y
/// and z; SIZE, TYPE and COUNT match FIELDS; POINTS = WIDTH x HEIGHT; and the data holds
/// POINTS points (ascii: lines; binary: bytes; binary_compressed: the compressed block and its
/// uncompressed size). Open3D pads a short ascii file with zeros and trusts the header, so a
/// lying header would otherwise give phantom points at the origin. Throws dfsr::Error naming
/// the file and the problem; returns the number of points.
long long CheckPcdHeader(const std::string& path);

}  // namespace dfsr::datasets::detail
