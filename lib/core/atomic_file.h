// Files written whole or not at all: a reader (or a resumed run) never sees
// a half-written summary, table or report, and a full disk is named.
#pragma once

#include <string>
#include <string_view>

namespace screwdem {

/// Write `contents` to `path` through a temporary file beside it: written,
/// checked, synced to disk, then renamed over `path`, so a kill or a full
/// disk leaves the previous `path` whole. Throws Error naming `path` and the
/// system's reason ("No space left on device") when any of it fails; the
/// temporary file is removed then.
void write_file_atomically(const std::string& path, std::string_view contents);

/// Sync `path` to disk and rename it over `target`, the last half of
/// write_file_atomically, for files written by a library of their own
/// (HDF5): throws Error naming `target` and the reason.
void sync_and_rename(const std::string& path, const std::string& target);

/// The system's text for errno `code`, as "No space left on device".
std::string system_reason(int code);

}  // namespace screwdem
