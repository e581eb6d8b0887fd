#include "trainer/export/npy.h"

#include <bit>
#include <cstring>
#include <limits>
#include <string_view>

#include "trainer/export/error.h"
#include "trainer/export/file_bytes.h"

namespace ptn::out {
namespace {

constexpr std::string_view kMagic = "\x93NUMPY";
constexpr std::size_t kAlign = 64;              // numpy aligns the data to 64 bytes
constexpr std::size_t kMaxAxes = 32;            // numpy's own limit (NPY_MAXDIMS)
constexpr std::size_t kNpyMaxHeader = 1 << 16;  // real headers are ~100 bytes
constexpr std::size_t kNpyMaxFileBytes = std::size_t{1} << 30;

std::string shape_text(std::span<const std::size_t> shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  if (shape.size() == 1) s += ",";  // Python's one-element tuple
  return s + ")";
}

// A cursor over the header dict, a tiny subset of Python literal syntax.
class HeaderParser {
 public:
  HeaderParser(std::string_view text, const std::string& name) : text_(text), name_(name) {}

  [[noreturn]] void fail(const std::string& why) const { throw ExportError(name_ + ": bad .npy header: " + why); }
  void skip_space() {
    while (pos_ < text_.size() &&
           (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\n' || text_[pos_] == '\r'))
      ++pos_;
  }
  // Consumes `c` (after spaces) if it is next.
  bool accept(char c) {
    skip_space();
    if (pos_ < text_.size() && text_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  void expect(char c) {
    if (!accept(c)) fail(std::string("expected '") + c + "'");
  }
  std::string quoted() {
    skip_space();
    if (pos_ >= text_.size() || (text_[pos_] != '\'' && text_[pos_] != '"')) fail("expected a quoted string");
    const char q = text_[pos_++];
    const std::size_t end = text_.find(q, pos_);
    if (end == std::string_view::npos) fail("unterminated string");
    std::string s(text_.substr(pos_, end - pos_));
    pos_ = end + 1;
    return s;
  }
  bool boolean() {
    skip_space();
    for (auto [word, value] : {std::pair{std::string_view("True"), true}, std::pair{std::string_view("False"), false}})
      if (text_.substr(pos_, word.size()) == word) {
        pos_ += word.size();
        return value;
      }
    fail("expected True or False");
  }
  std::vector<std::size_t> tuple() {
    expect('(');
    std::vector<std::size_t> shape;
    while (!accept(')')) {
      if (shape.size() == kMaxAxes) fail("more than 32 axes");
      skip_space();
      std::size_t v = 0;
      const std::size_t start = pos_;
      while (pos_ < text_.size() && text_[pos_] >= '0' && text_[pos_] <= '9') {
        if (v > (std::numeric_limits<std::size_t>::max() - 9) / 10) fail("shape entry too large");
        v = v * 10 + std::size_t(text_[pos_++] - '0');
      }
      if (pos_ == start) fail("expected a non-negative integer in the shape");
      shape.push_back(v);
      if (!accept(',')) {
        expect(')');
        break;
      }
    }
    return shape;
  }
  bool at_end() {
    skip_space();
    return pos_ == text_.size();
  }

 private:
  std::string_view text_;
  const std::string& name_;
  std::size_t pos_ = 0;
};

struct Header {
  std::string descr;
  bool fortran = false;
  std::vector<std::size_t> shape;
};

Header parse_header(std::string_view text, const std::string& name) {
  HeaderParser p(text, name);
  Header h;
  bool seen_descr = false, seen_order = false, seen_shape = false;
  p.expect('{');
  while (!p.accept('}')) {
    const std::string key = p.quoted();
    p.expect(':');
    bool* seen = nullptr;
    if (key == "descr") {
      h.descr = p.quoted(), seen = &seen_descr;
    } else if (key == "fortran_order") {
      h.fortran = p.boolean(), seen = &seen_order;
    } else if (key == "shape") {
      h.shape = p.tuple(), seen = &seen_shape;
    } else {
      p.fail("unknown key '" + key.substr(0, 40) + "'");
    }
    if (*seen) p.fail("key '" + key + "' given twice");
    *seen = true;
    if (!p.accept(',')) {
      p.expect('}');
      break;
    }
  }
  if (!p.at_end()) p.fail("text after the dict");
  if (!seen_descr || !seen_order || !seen_shape) p.fail("needs descr, fortran_order and shape");
  return h;
}

std::uint64_t read_le(const std::uint8_t* p, std::size_t n) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < n; ++i) v |= std::uint64_t{p[i]} << (8 * i);
  return v;
}

}  // namespace

namespace {

// encode_npy, with `name` (the file to be, or "npy") in the errors.
std::vector<std::uint8_t> encode(std::span<const float> values, std::span<const std::size_t> shape,
                                 const std::string& name) {
  if (shape.size() > kMaxAxes) throw ExportError(name + ": more than 32 axes");
  std::size_t count = 1;
  for (std::size_t n : shape) {
    if (n != 0 && count > std::numeric_limits<std::size_t>::max() / n) throw ExportError(name + ": shape overflows");
    count *= n;
  }
  if (count != values.size())
    throw ExportError(name + ": shape " + shape_text(shape) + " holds " + std::to_string(count) + " values, given " +
                      std::to_string(values.size()));
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': " + shape_text(shape) + ", }";
  // Pad with spaces and end with a newline so that the data starts on a 64-byte boundary.
  const std::size_t unpadded = kMagic.size() + 4 + header.size() + 1;
  header.append((kAlign - unpadded % kAlign) % kAlign, ' ');
  header += '\n';
  std::vector<std::uint8_t> out(kMagic.begin(), kMagic.end());
  out.push_back(1), out.push_back(0);  // version 1.0: a 2-byte header length
  out.push_back(std::uint8_t(header.size() & 0xff)), out.push_back(std::uint8_t(header.size() >> 8));
  out.insert(out.end(), header.begin(), header.end());
  out.reserve(out.size() + values.size() * 4);
  for (float f : values) {
    const auto bits = std::bit_cast<std::uint32_t>(f);  // little-endian whatever the host
    for (int b = 0; b < 4; ++b) out.push_back(std::uint8_t(bits >> (8 * b)));
  }
  return out;
}

}  // namespace

std::vector<std::uint8_t> encode_npy(std::span<const float> values, std::span<const std::size_t> shape) {
  return encode(values, shape, "npy");
}

void write_npy(const std::filesystem::path& path, std::span<const float> values, std::span<const std::size_t> shape) {
  write_file_bytes(path, encode(values, shape, path.string()));
}

NpyArray decode_npy(std::span<const std::uint8_t> bytes, const std::string& name) {
  if (bytes.size() < kMagic.size() + 4 || std::memcmp(bytes.data(), kMagic.data(), kMagic.size()) != 0)
    throw ExportError(name + ": not a .npy file (no \\x93NUMPY magic)");
  const std::uint8_t major = bytes[6];
  if (major < 1 || major > 3 || bytes[7] != 0)
    throw ExportError(name + ": unsupported .npy version " + std::to_string(major) + "." + std::to_string(bytes[7]));
  const std::size_t len_bytes = major == 1 ? 2 : 4;
  const std::size_t prefix = kMagic.size() + 2 + len_bytes;
  if (bytes.size() < prefix) throw ExportError(name + ": truncated .npy header");
  const std::uint64_t header_len = read_le(bytes.data() + 8, len_bytes);
  if (header_len > kNpyMaxHeader || header_len > bytes.size() - prefix)
    throw ExportError(name + ": .npy header length " + std::to_string(header_len) + " runs past the file");
  const std::string_view text(reinterpret_cast<const char*>(bytes.data() + prefix), header_len);
  const Header h = parse_header(text, name);
  if (h.fortran) throw ExportError(name + ": Fortran-order .npy arrays are not supported");

  std::size_t elem = 0;
  if (h.descr == "<f4") {
    elem = 4;
  } else if (h.descr == "<f8") {
    elem = 8;
  } else if (h.descr == "|u1" || h.descr == "|b1") {
    elem = 1;
  } else {
    throw ExportError(name + ": .npy dtype '" + h.descr.substr(0, 16) + "' is not <f4, <f8, |u1 or |b1");
  }
  const std::size_t data_bytes = bytes.size() - prefix - header_len;
  std::size_t count = 1;
  for (std::size_t n : h.shape) {
    // Bounded by the data present, so a huge shape cannot make us allocate.
    if (n != 0 && count > data_bytes / n)
      throw ExportError(name + ": .npy shape " + shape_text(h.shape) + " needs more data than the file holds");
    count *= n;
  }
  if (count * elem != data_bytes)
    throw ExportError(name + ": .npy shape " + shape_text(h.shape) + " needs " + std::to_string(count * elem) +
                      " data bytes, the file has " + std::to_string(data_bytes));

  NpyArray a;
  a.shape = h.shape;
  a.values.resize(count);
  const std::uint8_t* data = bytes.data() + prefix + header_len;
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint8_t* p = data + i * elem;
    if (elem == 4) {
      a.values[i] = std::bit_cast<float>(static_cast<std::uint32_t>(read_le(p, 4)));
    } else if (elem == 8) {
      const double d = std::bit_cast<double>(read_le(p, 8));
      // Out of float range is undefined behaviour for a cast: saturate to infinity explicitly.
      const double big = std::numeric_limits<float>::max();
      a.values[i] = d > big    ? std::numeric_limits<float>::infinity()
                    : d < -big ? -std::numeric_limits<float>::infinity()
                               : static_cast<float>(d);
    } else {
      a.values[i] = h.descr == "|b1" ? float(p[0] != 0) : float(p[0]);
    }
  }
  return a;
}

NpyArray read_npy(const std::filesystem::path& path) {
  const auto bytes = read_file_bytes(path, kNpyMaxFileBytes);
  return decode_npy(bytes, path.string());
}

}  // namespace ptn::out
