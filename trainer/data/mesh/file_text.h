// Internal to the mesh loaders: reading a whole file with a size limit.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace ptn::data::detail {

// Reads a regular file of at most max_bytes; DataError naming the path otherwise
// (missing, a directory, unreadable, empty, or too large).
std::string read_file(const std::filesystem::path& path, std::uintmax_t max_bytes);

}  // namespace ptn::data::detail
