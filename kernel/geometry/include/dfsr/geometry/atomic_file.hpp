// Output files that are whole or absent: every writer of dfsr (results, reports, roadmap and
// map files) goes through these, so a full disk or a read-only folder is a clear error naming
// the file, never a truncated file reported as written. Here, beside fnv1a.hpp, because this
// is the one library every writer links; it needs only POSIX.
#pragma once

#include <string>
#include <string_view>

namespace dfsr {

/// Writes `bytes` to `path` so that a reader sees the old file or the whole new one: into a
/// temporary file beside it (`path`.tmp.<pid>), every write and the close checked, then renamed
/// over `path`. Throws dfsr::Error "cannot write PATH: REASON" (e.g. "No space left on device",
/// "Read-only file system"); the temporary file is removed and `path` is left as it was.
void WriteFileAtomically(const std::string& path, std::string_view bytes);

/// Appends `bytes` to `path` (created, mode 0644, if missing). If a write fails part-way the
/// file is cut back to its previous length, so no partial record is left behind (appends from
/// several processes must each be one record: O_APPEND keeps them whole). Throws dfsr::Error
/// naming the file and the reason.
void AppendToFile(const std::string& path, std::string_view bytes);

}  // namespace dfsr
