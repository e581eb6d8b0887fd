// Reading and writing triangle meshes: Wavefront OBJ (through tinyobjloader) and OFF
// (by hand). Every failure is a DataError naming the file and the cause; the parsers
// are meant to survive fuzzing: no crash, no hang, memory bounded by the input size.
//
// Both formats: polygons are fan-triangulated (v0, vi, vi+1); triangles that repeat
// an index are dropped; an index out of range, a non-finite or non-numeric coordinate,
// or a mesh left with no triangle is an error. Vertices no face uses are kept.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "trainer/data/mesh.h"

namespace ptn::data {

// Loads a .obj or .off file (extension case-insensitive); for .obj, faces take the
// diffuse colour Kd of their material from the .mtl files it names, if all can be read.
Mesh load_mesh(const std::filesystem::path& path);

// Parses OBJ text (v and f lines; negative indices are relative; no .mtl is read).
// `name` is the file or object named in errors.
Mesh parse_obj(std::string_view text, const std::string& name);

// Parses OFF text: header OFF (or COFF, NOFF, CNOFF, STOFF...), optionally with the
// counts on the same line, `#` comments, extra per-vertex and per-face values ignored.
Mesh parse_off(std::string_view text, const std::string& name);

// Writes a plain OBJ (v and f lines only, 1-based indices).
void write_obj(const std::filesystem::path& path, const Mesh& mesh);

}  // namespace ptn::data
