#include "trainer/export/file_bytes.h"

#include <fstream>
#include <string>
#include <system_error>

#include "trainer/export/error.h"

namespace ptn::out {

std::vector<std::uint8_t> read_file_bytes(const std::filesystem::path& path, std::size_t max_bytes) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw ExportError(path.string() + ": cannot read: " + ec.message());
  if (size > max_bytes)
    throw ExportError(path.string() + ": " + std::to_string(size) + " bytes is larger than the " +
                      std::to_string(max_bytes) + " this reader accepts");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ExportError(path.string() + ": cannot open for reading");
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  // A file that shrank while being read is read short; keep what arrived.
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  return bytes;
}

void write_file_bytes(const std::filesystem::path& path, std::span<const std::uint8_t> bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw ExportError(path.string() + ": cannot open for writing");
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw ExportError(path.string() + ": write failed (disk full?)");
}

}  // namespace ptn::out
