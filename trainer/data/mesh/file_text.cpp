#include "trainer/data/mesh/file_text.h"

#include <fstream>
#include <system_error>

#include "trainer/data/error.h"

namespace ptn::data::detail {

std::string read_file(const std::filesystem::path& path, std::uintmax_t max_bytes) {
  const std::string name = path.string();
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw DataError(name + ": no such file");
  if (std::filesystem::is_directory(status)) throw DataError(name + ": is a directory, not a file");
  if (!std::filesystem::is_regular_file(status)) throw DataError(name + ": not a regular file");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw DataError(name + ": cannot read its size (" + ec.message() + ")");
  if (size == 0) throw DataError(name + ": empty file");
  if (size > max_bytes)
    throw DataError(name + ": " + std::to_string(size) + " bytes, more than the limit of " + std::to_string(max_bytes));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(name + ": cannot open for reading");
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  // A file that shrank while being read is an error, not a silently short mesh.
  if (in.gcount() != static_cast<std::streamsize>(size)) throw DataError(name + ": read failed");
  return text;
}

}  // namespace ptn::data::detail
