#include "trainer/data/mesh/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <fstream>

#include "trainer/data/error.h"
#include "trainer/data/mesh/file_text.h"
#include "trainer/data/mesh/obj_detail.h"
#include "trainer/data/mesh/text_scan.h"

namespace ptn::data {
namespace {

// ShapeNet's largest models are a few hundred MB; beyond this a file is refused, not read.
constexpr std::uintmax_t kMaxMeshBytes = std::uintmax_t{1} << 30;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

}  // namespace

Mesh load_mesh(const std::filesystem::path& path) {
  const std::string name = path.string();
  const std::string extension = lower(path.extension().string());
  if (extension != ".obj" && extension != ".off")
    throw DataError(name + ": unknown mesh format '" + path.extension().string() + "' (expected .obj or .off)");
  const std::string text = detail::read_file(path, kMaxMeshBytes);
  if (extension == ".off") return parse_off(text, name);
  const std::filesystem::path folder = path.parent_path();
  return detail::parse_obj_text(text, name, &folder);
}

void write_obj(const std::filesystem::path& path, const Mesh& mesh) {
  const std::string name = path.string();
  for (const auto& t : mesh.triangles) {
    for (auto v : t)
      if (v >= mesh.vertices.size()) throw DataError(name + ": cannot write a triangle with index out of range");
  }
  std::string body;
  body.reserve(mesh.vertices.size() * 36 + mesh.triangles.size() * 24);
  for (const auto& v : mesh.vertices) {
    body += "v ";
    text::append_float(body, v.x());
    body += ' ';
    text::append_float(body, v.y());
    body += ' ';
    text::append_float(body, v.z());
    body += '\n';
  }
  for (const auto& t : mesh.triangles) {
    body += 'f';
    for (auto v : t) {
      body += ' ';
      body += std::to_string(v + std::uint64_t{1});
    }
    body += '\n';
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw DataError(name + ": cannot open for writing");
  out.write(body.data(), static_cast<std::streamsize>(body.size()));
  out.close();
  if (!out) throw DataError(name + ": write failed");
}

}  // namespace ptn::data
