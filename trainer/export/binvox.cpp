#include "trainer/export/binvox.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string_view>

#include "trainer/export/error.h"
#include "trainer/export/file_bytes.h"

namespace ptn::out {
namespace {

constexpr std::uint32_t kMaxSize = 512;   // 128 MiB of voxels
constexpr std::size_t kMaxHeader = 4096;  // real headers are ~60 bytes
constexpr std::size_t kMaxFileBytes = std::size_t{1} << 28;

// The cube side of a flat N^3 volume, or 0 if the size is not a cube.
std::uint32_t cube_side(std::size_t size) {
  auto n = static_cast<std::uint64_t>(std::llround(std::cbrt(static_cast<double>(size))));
  return n * n * n == size && n <= 65535 ? static_cast<std::uint32_t>(n) : 0;
}

// Binvox's linear index of our voxel (d, h, w).
std::size_t binvox_index(std::uint32_t n, std::uint32_t d, std::uint32_t h, std::uint32_t w) {
  const std::size_t x = n - 1 - w, z = d, y = h;
  return (x * n + z) * n + y;
}

std::string number(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back exactly
  return std::string(buf, r.ptr);
}

// Splits the header into whitespace-separated words; one line at a time.
std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

template <typename T>
bool parse(std::string_view s, T& v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace

data::Volume threshold_volume(std::span<const float> values, float threshold) {
  const std::uint32_t n = cube_side(values.size());
  if (n < 2) throw ExportError("volume of " + std::to_string(values.size()) + " values is not N^3 with N >= 2");
  data::Volume v(n);
  for (std::size_t i = 0; i < values.size(); ++i) v.voxels[i] = values[i] > threshold;  // NaN is empty
  return v;
}

std::vector<std::uint8_t> encode_binvox(const data::Volume& volume) {
  const std::uint32_t n = volume.size;
  if (n < 2 || volume.voxels.size() != std::size_t{n} * n * n)
    throw ExportError("binvox: volume must be N^3 voxels with N >= 2");
  const double nd = n;
  const double t = -nd / (nd - 1), s = 2 * nd / (nd - 1);
  const std::string header = "#binvox 1\ndim " + std::to_string(n) + " " + std::to_string(n) + " " + std::to_string(n) +
                             "\ntranslate " + number(t) + " " + number(t) + " " + number(t) + "\nscale " + number(s) +
                             "\ndata\n";
  std::vector<std::uint8_t> out(header.begin(), header.end());
  // Run-length pairs (value, count 1..255) in binvox order: x, then z, then y fastest.
  std::uint8_t value = 0, count = 0;
  for (std::uint32_t x = 0; x < n; ++x)
    for (std::uint32_t z = 0; z < n; ++z)
      for (std::uint32_t y = 0; y < n; ++y) {
        const std::uint8_t v = volume.at(z, y, n - 1 - x) != 0;
        if (count > 0 && (v != value || count == 255)) out.push_back(value), out.push_back(count), count = 0;
        value = v;
        ++count;
      }
  out.push_back(value), out.push_back(count);
  return out;
}

void write_binvox(const std::filesystem::path& path, std::span<const float> values, float threshold) {
  data::Volume volume;
  try {
    volume = threshold_volume(values, threshold);
  } catch (const ExportError& e) {
    throw ExportError(path.string() + ": " + e.what());  // the volume's error does not know the file
  }
  write_file_bytes(path, encode_binvox(volume));
}

BinvoxFile decode_binvox(std::span<const std::uint8_t> bytes, const std::string& name) {
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), std::min(bytes.size(), kMaxHeader));
  auto fail = [&](const std::string& why) -> ExportError { return ExportError(name + ": bad binvox file: " + why); };
  std::size_t pos = 0;
  // Returns the next line (without '\n'); the header must end within kMaxHeader bytes.
  auto next_line = [&]() {
    const std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) throw fail("header has no 'data' line");
    const std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    return line;
  };
  const auto first = words(next_line());
  if (first.size() != 2 || first[0] != "#binvox") throw fail("no '#binvox' magic");
  std::uint32_t n = 0;
  bool seen_translate = false, seen_scale = false;
  BinvoxFile file;
  for (;;) {
    const auto w = words(next_line());
    if (w.empty()) continue;
    if (w[0] == "data" && w.size() == 1) break;
    if (w[0] == "dim") {
      std::uint32_t dims[3];
      if (w.size() != 4 || !parse(w[1], dims[0]) || !parse(w[2], dims[1]) || !parse(w[3], dims[2]))
        throw fail("'dim' needs three integers");
      if (dims[0] != dims[1] || dims[1] != dims[2]) throw fail("only cubic volumes are supported");
      if (dims[0] < 2 || dims[0] > kMaxSize) throw fail("dim " + std::to_string(dims[0]) + " is not in 2 .. 512");
      n = dims[0];
    } else if (w[0] == "translate") {
      if (w.size() != 4) throw fail("'translate' needs three numbers");
      for (int a = 0; a < 3; ++a)
        if (!parse(w[a + 1], file.translate[a]) || !std::isfinite(file.translate[a]))
          throw fail("'translate' needs three finite numbers");
      seen_translate = true;
    } else if (w[0] == "scale") {
      if (w.size() != 2 || !parse(w[1], file.scale) || !std::isfinite(file.scale) || file.scale <= 0)
        throw fail("'scale' needs one positive number");
      seen_scale = true;
    } else {
      throw fail("unknown header line '" + std::string(w[0].substr(0, 32)) + "'");
    }
  }
  if (n == 0) throw fail("no 'dim' line");
  if (!seen_translate || !seen_scale) throw fail("no 'translate' or 'scale' line");

  const std::size_t total = std::size_t{n} * n * n;
  const std::span<const std::uint8_t> data = bytes.subspan(pos);
  // Each pair covers at most 255 voxels: a too-short file is refused before allocating.
  if (data.size() / 2 < (total + 254) / 255)
    throw fail(std::to_string(data.size()) + " data bytes cannot hold " + std::to_string(total) + " voxels");
  std::vector<std::uint8_t> linear(total);
  std::size_t filled = 0, i = 0;
  for (; i + 1 < data.size() && filled < total; i += 2) {
    const std::uint8_t value = data[i], count = data[i + 1];
    if (value > 1) throw fail("voxel value " + std::to_string(value) + " is not 0 or 1");
    if (count > total - filled) throw fail("runs hold more than " + std::to_string(total) + " voxels");
    std::fill_n(linear.begin() + static_cast<std::ptrdiff_t>(filled), count, value);
    filled += count;
  }
  if (filled < total) throw fail("runs hold " + std::to_string(filled) + " of " + std::to_string(total) + " voxels");
  // Bytes after the last run are ignored, as binvox's own reader does.

  file.volume = data::Volume(n);
  for (std::uint32_t d = 0; d < n; ++d)
    for (std::uint32_t h = 0; h < n; ++h)
      for (std::uint32_t w = 0; w < n; ++w) file.volume.at(d, h, w) = linear[binvox_index(n, d, h, w)];
  return file;
}

BinvoxFile read_binvox(const std::filesystem::path& path) {
  const auto bytes = read_file_bytes(path, kMaxFileBytes);
  return decode_binvox(bytes, path.string());
}

}  // namespace ptn::out
