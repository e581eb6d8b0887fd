// OBJ through tinyobjloader, behind a validating filter. tinyobjloader alone turns
// bad numbers into 0, wraps huge indices through atoi, truncates polygons beyond 255
// vertices and lets a 20-byte `t` line allocate hundreds of kilobytes; so each line is checked here
// first, with its line number for the error, and tinyobjloader parses a canonical
// text of only what is needed: `v x y z`, triangles `f a b c` (polygons as fans, the
// indices as written, relative ones included) and, with materials, `mtllib` and `usemtl`.
#include <tiny_obj_loader.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <utility>
#include <vector>

#include "trainer/data/error.h"
#include "trainer/data/mesh/file_text.h"
#include "trainer/data/mesh/mesh_build.h"
#include "trainer/data/mesh/mesh_io.h"
#include "trainer/data/mesh/obj_detail.h"
#include "trainer/data/mesh/text_scan.h"

namespace ptn::data {
namespace {

constexpr std::int64_t kMaxIndex = std::numeric_limits<std::int32_t>::max();  // tinyobjloader's int
constexpr std::uintmax_t kMaxMtlBytes = std::uintmax_t{64} << 20;

struct LineError {
  const std::string& name;
  std::size_t line;
  [[noreturn]] void operator()(const std::string& what) const {
    throw DataError(name + ":" + std::to_string(line) + ": " + what);
  }
};

// Checks the optional "/vt", "//vn" or "/vt/vn" after a vertex index: not used, but a
// malformed one means a broken file.
bool valid_attribute_refs(std::string_view rest) {
  if (rest.empty()) return true;
  if (rest.front() != '/') return false;
  rest.remove_prefix(1);
  const auto slash = rest.find('/');
  const std::string_view vt = rest.substr(0, slash);
  std::int64_t value = 0;
  if (slash == std::string_view::npos) return text::parse_int(vt, value) && value != 0;
  const std::string_view vn = rest.substr(slash + 1);
  if (!vt.empty() && !(text::parse_int(vt, value) && value != 0)) return false;
  return text::parse_int(vn, value) && value != 0;
}

struct Filtered {
  std::string text;
  std::size_t vertices = 0;
};

// Validates the OBJ text line by line and writes the canonical text for tinyobjloader.
Filtered filter_obj(std::string_view input, const std::string& name, bool keep_materials) {
  if (input.find('\0') != std::string_view::npos) throw DataError(name + ": contains NUL bytes (binary data?)");
  Filtered out;
  out.text.reserve(input.size());
  std::vector<std::int64_t> refs;
  std::int64_t max_positive = 0;
  std::size_t max_positive_line = 0;
  text::Lines lines(input);
  std::string_view line;
  while (lines.next(line)) {
    const LineError fail{name, lines.number()};
    line = text::strip_comment(line);
    text::Tokens tokens(line);
    std::string_view key, token;
    if (!tokens.next(key)) continue;
    if (key == "v") {
      std::array<float, 3> xyz{};
      std::size_t count = 0;
      while (tokens.next(token)) {
        float value = 0;
        const auto parsed = text::parse_float(token, value);
        if (parsed == text::Number::NotANumber) fail("non-numeric vertex value " + text::quote(token));
        // Values after x y z (w, or a vertex colour) must be numbers but are not used.
        if (count < 3 && parsed == text::Number::NonFinite) fail("non-finite coordinate " + text::quote(token));
        if (count < 3) xyz[count] = value;
        ++count;
      }
      if (count < 3) fail("vertex with fewer than 3 coordinates");
      out.text += "v ";
      text::append_float(out.text, xyz[0]);
      out.text += ' ';
      text::append_float(out.text, xyz[1]);
      out.text += ' ';
      text::append_float(out.text, xyz[2]);
      out.text += '\n';
      ++out.vertices;
    } else if (key == "f") {
      refs.clear();
      while (tokens.next(token)) {
        const std::string_view vertex = token.substr(0, token.find('/'));
        std::int64_t index = 0;
        if (!text::parse_int(vertex, index)) fail("non-numeric face index " + text::quote(token));
        if (index == 0) fail("face index 0 (OBJ counts from 1)");
        if (index > kMaxIndex || index < -kMaxIndex) fail("face index " + std::to_string(index) + " out of range");
        if (index < 0 && -index > static_cast<std::int64_t>(out.vertices))
          fail("relative face index " + std::to_string(index) + " before the first vertex");
        if (!valid_attribute_refs(token.substr(vertex.size()))) fail("malformed face vertex " + text::quote(token));
        if (index > max_positive) {
          max_positive = index;
          max_positive_line = lines.number();
        }
        refs.push_back(index);
      }
      // A face of fewer than 3 vertices has no area: dropped, like a repeated index.
      for (std::size_t k = 1; k + 1 < refs.size(); ++k) {
        out.text += 'f';
        for (const auto ref : {refs[0], refs[k], refs[k + 1]}) {
          out.text += ' ';
          out.text += std::to_string(ref);  // canonical: no padding repeated along the fan
        }
        out.text += '\n';
      }
    } else if (keep_materials && (key == "usemtl" || key == "mtllib")) {
      out.text += line;
      out.text += '\n';
    }
    // Everything else (vn, vt, g, o, s, l, p, ...) does not shape the triangles.
  }
  if (max_positive > static_cast<std::int64_t>(out.vertices))
    LineError{name, max_positive_line}("face index " + std::to_string(max_positive) + " out of range (" +
                                       std::to_string(out.vertices) + " vertices)");
  return out;
}

// True if every material of an .mtl text has one Kd line of three finite numbers
// (tinyobjloader would make a material without Kd black).
bool valid_mtl(std::string_view mtl) {
  text::Lines lines(mtl);
  std::string_view line, key, token;
  bool open = false, has_kd = false;  // inside a newmtl block, and whether it gave Kd
  while (lines.next(line)) {
    text::Tokens tokens(text::strip_comment(line));
    if (!tokens.next(key)) continue;
    if (key == "newmtl") {
      if (open && !has_kd) return false;
      open = true;
      has_kd = false;
      continue;
    }
    if (key != "Kd") continue;
    int count = 0;
    float value = 0;
    while (tokens.next(token)) {
      if (text::parse_float(token, value) != text::Number::Ok) return false;
      ++count;
    }
    if (count != 3) return false;
    has_kd = true;
  }
  return !open || has_kd;
}

// Reads the .mtl files an OBJ names from one folder; remembers any failure.
class FolderMaterialReader final : public tinyobj::MaterialReader {
 public:
  explicit FolderMaterialReader(std::filesystem::path folder) : folder_(std::move(folder)) {}

  bool operator()(const std::string& file, std::vector<tinyobj::material_t>* materials,
                  std::map<std::string, int>* names, std::string* warn, std::string* err) override {
    try {
      const std::string mtl = detail::read_file(folder_ / file, kMaxMtlBytes);
      if (mtl.find('\0') != std::string::npos || !valid_mtl(mtl)) {
        failed_ = true;
        return false;
      }
      std::istringstream in(mtl);
      tinyobj::LoadMtl(names, materials, &in, warn, err);
      return true;
    } catch (const DataError&) {
      failed_ = true;
      return false;
    }
  }
  bool failed() const { return failed_; }

 private:
  std::filesystem::path folder_;
  bool failed_ = false;
};

}  // namespace

namespace detail {

Mesh parse_obj_text(std::string_view text, const std::string& name, const std::filesystem::path* mtl_dir) {
  Filtered filtered = filter_obj(text, name, mtl_dir != nullptr);
  const std::size_t vertex_count = filtered.vertices;

  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warn, err;
  std::istringstream in(std::move(filtered.text));
  std::optional<FolderMaterialReader> reader;
  if (mtl_dir) reader.emplace(*mtl_dir);
  const bool ok = tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &in, reader ? &*reader : nullptr,
                                   /*triangulate=*/false, /*default_vcols_fallback=*/false);
  if (!ok) throw DataError(name + ": " + err.substr(0, err.find('\n')));
  if (attrib.vertices.size() != 3 * vertex_count) throw DataError(name + ": vertex count mismatch after parsing");

  Mesh mesh;
  mesh.vertices.reserve(vertex_count);
  for (std::size_t i = 0; i < vertex_count; ++i)
    mesh.vertices.emplace_back(attrib.vertices[3 * i], attrib.vertices[3 * i + 1], attrib.vertices[3 * i + 2]);

  bool colored = reader && !reader->failed() && !materials.empty();
  for (const auto& shape : shapes) {
    const auto& m = shape.mesh;
    // The filter wrote only triangles, so every face has exactly 3 indices.
    if (m.indices.size() != 3 * m.num_face_vertices.size() || m.material_ids.size() != m.num_face_vertices.size())
      throw DataError(name + ": unexpected face layout after parsing");
    for (std::size_t f = 0; f < m.num_face_vertices.size(); ++f) {
      std::array<std::uint32_t, 3> t{};
      for (int k = 0; k < 3; ++k) {
        const int v = m.indices[3 * f + k].vertex_index;
        if (v < 0 || static_cast<std::size_t>(v) >= vertex_count)
          throw DataError(name + ": face index " + std::to_string(v + 1) + " out of range (" +
                          std::to_string(vertex_count) + " vertices)");
        t[k] = static_cast<std::uint32_t>(v);
      }
      const std::size_t before = mesh.triangles.size();
      add_fan(mesh, t.data(), 3);
      if (!colored || mesh.triangles.size() == before) continue;
      const int id = m.material_ids[f];
      if (id < 0 || static_cast<std::size_t>(id) >= materials.size()) {
        colored = false;  // a face without material: the mesh stays uncoloured
        continue;
      }
      const auto& kd = materials[static_cast<std::size_t>(id)].diffuse;
      mesh.colors.emplace_back(std::clamp(kd[0], 0.0f, 1.0f), std::clamp(kd[1], 0.0f, 1.0f),
                               std::clamp(kd[2], 0.0f, 1.0f));
    }
  }
  if (!colored) mesh.colors.clear();
  check_parsed(mesh, name);
  return mesh;
}

}  // namespace detail

Mesh parse_obj(std::string_view text, const std::string& name) { return detail::parse_obj_text(text, name, nullptr); }

}  // namespace ptn::data
