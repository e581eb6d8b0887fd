// OFF by hand, one record per line (as every writer of ModelNet and Princeton files does):
//   [ST][C][N]OFF [V F [E]]      the counts may share the header line, even its token (ModelNet's "OFF490")
//   V F [E]                      if not on the header line
//   x y z [extra values]         V vertex lines (normals, colours, texture coordinates ignored)
//   n i1 .. in [colour values]   F face lines, 0-based indices
// `#` starts a comment anywhere; blank lines are skipped; what follows the faces is ignored.
#include <cstdint>
#include <string>
#include <vector>

#include "trainer/data/error.h"
#include "trainer/data/mesh/mesh_build.h"
#include "trainer/data/mesh/mesh_io.h"
#include "trainer/data/mesh/text_scan.h"

namespace ptn::data {
namespace {

// The shortest vertex line is "0 0 0\n" and the shortest face line "3 0 1 2\n".
constexpr std::uint64_t kMinVertexBytes = 6, kMinFaceBytes = 8;

class OffReader {
 public:
  OffReader(std::string_view text, const std::string& name) : lines_(text), name_(name) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw DataError(name_ + ":" + std::to_string(lines_.number()) + ": " + what);
  }

  // The next line with content, comment stripped; false at the end of the text.
  bool next_content(std::string_view& line) {
    while (lines_.next(line)) {
      line = text::strip_comment(line);
      if (!text::is_empty(line)) return true;
    }
    return false;
  }

  std::uint64_t count(std::string_view token, const char* what) const {
    std::int64_t value = 0;
    if (!text::parse_int(token, value) || value < 0) fail(std::string("bad ") + what + " count " + text::quote(token));
    return static_cast<std::uint64_t>(value);
  }

  // Checks that the token is a number (extra values are ignored but must be values).
  void expect_number(std::string_view token) const {
    float value = 0;
    if (text::parse_float(token, value) == text::Number::NotANumber) fail("non-numeric value " + text::quote(token));
  }

  Mesh read() {
    std::string_view line, token;
    if (!next_content(line)) throw DataError(name_ + ": empty, no OFF header");
    text::Tokens header(line);
    header.next(token);
    const auto off = token.find("OFF");
    // Prefixes name extra per-vertex data: ST texture coordinates, C colour, N normal.
    if (off == std::string_view::npos || token.substr(0, off).find_first_not_of("STCN") != std::string_view::npos)
      fail("not an OFF file (header " + text::quote(token) + ")");
    std::vector<std::string_view> counts;
    if (off + 3 < token.size()) counts.push_back(token.substr(off + 3));
    while (header.next(token)) counts.push_back(token);
    if (!counts.empty() && counts.front() == "BINARY") fail("binary OFF is not supported");
    if (counts.empty()) {
      if (!next_content(line)) fail("missing vertex and face counts");
      text::Tokens tokens(line);
      while (tokens.next(token) && counts.size() < 4) counts.push_back(token);
    }
    if (counts.size() < 2 || counts.size() > 3) fail("expected counts 'vertices faces [edges]'");
    const std::uint64_t vertex_count = count(counts[0], "vertex");
    const std::uint64_t face_count = count(counts[1], "face");
    if (counts.size() == 3) count(counts[2], "edge");
    // Refuse counts the rest of the text cannot hold before allocating anything for them.
    const std::uint64_t room = lines_.remaining() + 1;
    if (vertex_count > room / kMinVertexBytes || face_count > room / kMinFaceBytes ||
        vertex_count * kMinVertexBytes + face_count * kMinFaceBytes > room + kMinVertexBytes + kMinFaceBytes)
      fail("counts of " + std::to_string(vertex_count) + " vertices and " + std::to_string(face_count) +
           " faces cannot fit in the remaining " + std::to_string(lines_.remaining()) + " bytes");
    if (vertex_count > std::uint64_t{UINT32_MAX}) fail("more vertices than 32-bit indices can address");
    if (face_count == 0) fail("no faces");

    Mesh mesh;
    mesh.vertices.reserve(vertex_count);
    for (std::uint64_t i = 0; i < vertex_count; ++i) {
      if (!next_content(line))
        fail("text ends after " + std::to_string(i) + " of " + std::to_string(vertex_count) + " vertices");
      text::Tokens tokens(line);
      float xyz[3] = {0, 0, 0};
      int n = 0;
      while (tokens.next(token)) {
        if (n < 3) {
          const auto parsed = text::parse_float(token, xyz[n]);
          if (parsed == text::Number::NotANumber) fail("non-numeric coordinate " + text::quote(token));
          if (parsed == text::Number::NonFinite) fail("non-finite coordinate " + text::quote(token));
        } else {
          expect_number(token);
        }
        ++n;
      }
      if (n < 3) fail("vertex with fewer than 3 coordinates");
      mesh.vertices.emplace_back(xyz[0], xyz[1], xyz[2]);
    }

    std::vector<std::uint32_t> polygon;
    mesh.triangles.reserve(face_count);
    for (std::uint64_t f = 0; f < face_count; ++f) {
      if (!next_content(line))
        fail("text ends after " + std::to_string(f) + " of " + std::to_string(face_count) + " faces");
      text::Tokens tokens(line);
      tokens.next(token);
      std::int64_t n = 0;
      if (!text::parse_int(token, n) || n < 0) fail("bad face vertex count " + text::quote(token));
      polygon.clear();
      // Each index is read before it is stored, so a huge n cannot allocate more than the line holds.
      for (std::int64_t k = 0; k < n; ++k) {
        if (!tokens.next(token)) fail("face lists fewer than its " + std::to_string(n) + " indices");
        std::int64_t index = 0;
        if (!text::parse_int(token, index)) fail("non-numeric face index " + text::quote(token));
        if (index < 0 || static_cast<std::uint64_t>(index) >= vertex_count)
          fail("face index " + std::to_string(index) + " out of range (" + std::to_string(vertex_count) + " vertices)");
        polygon.push_back(static_cast<std::uint32_t>(index));
      }
      while (tokens.next(token)) expect_number(token);  // a face colour
      // Faces of fewer than 3 vertices have no area: dropped, like repeated indices.
      detail::add_fan(mesh, polygon.data(), polygon.size());
    }
    detail::check_parsed(mesh, name_);
    return mesh;
  }

 private:
  text::Lines lines_;
  const std::string& name_;
};

}  // namespace

Mesh parse_off(std::string_view text, const std::string& name) {
  if (text.find('\0') != std::string_view::npos) throw DataError(name + ": contains NUL bytes (binary data?)");
  return OffReader(text, name).read();
}

}  // namespace ptn::data
