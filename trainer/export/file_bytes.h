// Whole-file reads and writes for the exporters, with errors that name the file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

namespace ptn::out {

// Reads a whole file, refusing ones larger than max_bytes (so a reader's memory stays bounded).
std::vector<std::uint8_t> read_file_bytes(const std::filesystem::path& path, std::size_t max_bytes);

// Writes bytes to path (replacing it); ExportError naming the path if that fails.
void write_file_bytes(const std::filesystem::path& path, std::span<const std::uint8_t> bytes);

}  // namespace ptn::out
