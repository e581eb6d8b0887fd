// Mesh parsers and the OBJ writer: fixtures in tests/data/files and in-memory texts.
#include "trainer/data/mesh/mesh_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "trainer/data/error.h"
#include "trainer/data/rng.h"

namespace ptn::data {
namespace {

const std::filesystem::path kFiles = PTN_TEST_FILES;

// The triangles of mesh_cube.obj, 0-based.
const std::vector<std::array<std::uint32_t, 3>> kCubeTriangles = {{0, 3, 2}, {0, 2, 1}, {4, 5, 6}, {4, 6, 7},
                                                                  {0, 1, 5}, {0, 5, 4}, {3, 7, 6}, {3, 6, 2},
                                                                  {0, 4, 7}, {0, 7, 3}, {1, 2, 6}, {1, 6, 5}};

// The message of the DataError that `f` throws, or a failure if it throws none.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const DataError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no DataError thrown";
  return "";
}

void expect_unit_cube(const Mesh& mesh) {
  ASSERT_EQ(mesh.vertices.size(), 8u);
  for (const auto& v : mesh.vertices) EXPECT_EQ(v.cwiseAbs(), Eigen::Vector3f::Constant(0.5f));  // exact
  EXPECT_EQ(mesh.vertices[6], Eigen::Vector3f(0.5f, 0.5f, 0.5f));
  EXPECT_EQ(mesh.triangles, kCubeTriangles);
  EXPECT_TRUE(mesh.colors.empty());
}

// A fresh folder under the test's temporary directory.
std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / ("ptn_mesh_io_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(MeshIo, LoadsTheCubeFixturesInBothFormats) {
  expect_unit_cube(load_mesh(kFiles / "mesh_cube.obj"));
  expect_unit_cube(load_mesh(kFiles / "mesh_cube.off"));
}

TEST(MeshIo, QuadsAreFanTriangulated) {
  // Quad (a b c d) becomes (a b c), (a c d): the fixture's quads give exactly the cube's triangles.
  expect_unit_cube(load_mesh(kFiles / "mesh_quads.obj"));
}

TEST(MeshIo, NegativeObjIndicesCountBackFromTheLastVertex) {
  expect_unit_cube(load_mesh(kFiles / "mesh_negative.obj"));
}

TEST(MeshIo, ExtensionIsCaseInsensitive) {
  const auto dir = scratch("case");
  std::filesystem::copy_file(kFiles / "mesh_cube.obj", dir / "CUBE.OBJ");
  std::filesystem::copy_file(kFiles / "mesh_cube.off", dir / "cube.Off");
  expect_unit_cube(load_mesh(dir / "CUBE.OBJ"));
  expect_unit_cube(load_mesh(dir / "cube.Off"));
}

TEST(MeshIo, ObjTakesFaceColoursFromTheMtlNextToIt) {
  const Mesh mesh = load_mesh(kFiles / "mesh_colored.obj");
  ASSERT_EQ(mesh.triangles.size(), 2u);
  ASSERT_EQ(mesh.colors.size(), 2u);
  // Kd of "red" and "blue", to 1e-6 (tinyobjloader's own decimal parser).
  EXPECT_LT((mesh.colors[0] - Eigen::Vector3f(0.8f, 0.1f, 0.2f)).cwiseAbs().maxCoeff(), 1e-6f);
  EXPECT_LT((mesh.colors[1] - Eigen::Vector3f(0.1f, 0.2f, 0.9f)).cwiseAbs().maxCoeff(), 1e-6f);
}

TEST(MeshIo, ParseObjReadsNoMtl) {
  std::ifstream in(kFiles / "mesh_colored.obj");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const Mesh mesh = parse_obj(text, "colored");
  EXPECT_EQ(mesh.triangles.size(), 2u);
  EXPECT_TRUE(mesh.colors.empty());
}

TEST(MeshIo, MissingOrBadMtlGivesNoColours) {
  const Mesh missing = load_mesh(kFiles / "mesh_missing_mtl.obj");
  EXPECT_EQ(missing.triangles.size(), 1u);
  EXPECT_TRUE(missing.colors.empty());

  const auto dir = scratch("badmtl");
  std::ofstream(dir / "m.obj") << "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nusemtl a\nf 1 2 3\n";
  std::ofstream(dir / "m.mtl") << "newmtl a\nKd 0.5 oops 0.5\n";
  const Mesh bad = load_mesh(dir / "m.obj");
  EXPECT_EQ(bad.triangles.size(), 1u);
  EXPECT_TRUE(bad.colors.empty());

  std::ofstream(dir / "k.obj") << "mtllib k.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nusemtl a\nf 1 2 3\n";
  std::ofstream(dir / "k.mtl") << "newmtl a\nKd 0.5 0.5 0.5\nnewmtl b\nKa 1 1 1\n";  // b has no Kd
  EXPECT_TRUE(load_mesh(dir / "k.obj").colors.empty());

  // A face before any usemtl has no material: no colours for the whole mesh.
  std::ofstream(dir / "n.obj") << "mtllib n.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\nusemtl a\nf 1 3 2\n";
  std::ofstream(dir / "n.mtl") << "newmtl a\nKd 0.5 0.5 0.5\n";
  const Mesh partial = load_mesh(dir / "n.obj");
  EXPECT_EQ(partial.triangles.size(), 2u);
  EXPECT_TRUE(partial.colors.empty());
}

TEST(MeshIo, BrokenFixturesNameTheFileAndTheCause) {
  const std::pair<const char*, const char*> cases[] = {
      {"mesh_broken_index.obj", "out of range"}, {"mesh_broken_token.obj", "non-numeric"},
      {"mesh_broken_noface.obj", "no faces"},    {"mesh_empty.obj", "empty file"},
      {"mesh_broken_nan.off", "non-finite"},     {"mesh_broken_counts.off", "cannot fit"},
      {"mesh_broken_token.off", "non-numeric"},  {"mesh_broken_index.off", "out of range"},
  };
  for (const auto& [file, cause] : cases) {
    const std::string message = error_of([f = file] { load_mesh(kFiles / f); });
    EXPECT_NE(message.find(file), std::string::npos) << message;
    EXPECT_NE(message.find(cause), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
  }
}

TEST(MeshIo, LoadRefusesMissingFilesDirectoriesAndUnknownFormats) {
  EXPECT_NE(error_of([] { load_mesh(kFiles / "mesh_no_such_file.obj"); }).find("no such file"), std::string::npos);
  EXPECT_NE(error_of([] { load_mesh(kFiles); }).find("unknown mesh format"), std::string::npos);
  const auto dir = scratch("dir");
  std::filesystem::create_directories(dir / "folder.obj");
  EXPECT_NE(error_of([&] { load_mesh(dir / "folder.obj"); }).find("is a directory"), std::string::npos);
  std::ofstream(dir / "mesh.stl") << "solid x\n";
  EXPECT_NE(error_of([&] { load_mesh(dir / "mesh.stl"); }).find("unknown mesh format"), std::string::npos);
}

TEST(MeshIo, ObjSkipsStatementsThatDoNotShapeTriangles) {
  const Mesh mesh = parse_obj(
      "# comment\r\nmtllib x.mtl\r\no thing\r\ng a b\r\ns 1\r\nvn 0 0 1\r\nvt 0.5 0.5\r\n"
      "t crease 8192/8192/8192\r\nv 0 0 0 1 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nl 1 2\r\np 1\r\nusemtl x\r\n"
      "f 1/1/1 2/1/1 3/1/1 # trailing comment\r\nf 3//1 2//1 1//1",
      "skip");
  ASSERT_EQ(mesh.vertices.size(), 3u);
  EXPECT_EQ(mesh.vertices[1], Eigen::Vector3f(1, 0, 0));
  const std::vector<std::array<std::uint32_t, 3>> expected = {{0, 1, 2}, {2, 1, 0}};
  EXPECT_EQ(mesh.triangles, expected);
}

TEST(MeshIo, ObjPolygonsBeyond255VerticesKeepAllTheirTriangles) {
  // tinyobjloader counts face vertices in a byte; the filter hands it triangles only.
  std::string text;
  for (int i = 0; i < 300; ++i) {  // appended piece by piece: GCC 12 warns falsely on "v " + std::string
    text += "v ";
    text += std::to_string(i);
    text += ' ';
    text += std::to_string(i * i % 7);
    text += " 0\n";
  }
  text += "f";
  for (int i = 1; i <= 300; ++i) {
    text += ' ';
    text += std::to_string(i);
  }
  const Mesh mesh = parse_obj(text, "big polygon");
  ASSERT_EQ(mesh.triangles.size(), 298u);
  EXPECT_EQ(mesh.triangles.back(), (std::array<std::uint32_t, 3>{0, 298, 299}));
}

TEST(MeshIo, DegenerateFacesAreDroppedNotErrors) {
  // OBJ: "f 1 1 2" repeats an index; "f 1 2" has two vertices; "f 1 -3 2" repeats vertex 1 relatively.
  const Mesh obj = parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 1 2\nf 1 2\nf 1 -3 2\nf 1 2 3\n", "degenerate");
  EXPECT_EQ(obj.triangles, (std::vector<std::array<std::uint32_t, 3>>{{0, 1, 2}}));
  // OFF: the quad (0 1 1 2) keeps only its fan triangle (0 1 2).
  const Mesh off = parse_off("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 0 1\n4 0 1 1 2\n", "degenerate");
  EXPECT_EQ(off.triangles, (std::vector<std::array<std::uint32_t, 3>>{{0, 1, 2}}));
  EXPECT_NE(error_of([] { parse_obj("v 0 0 0\nv 1 0 0\nf 1 1 2\n", "only"); }).find("no faces"), std::string::npos);
}

TEST(MeshIo, OffHeaderVariants) {
  const std::string body = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const std::vector<std::array<std::uint32_t, 3>> one = {{0, 1, 2}};
  EXPECT_EQ(parse_off("OFF\n3 1 0\n" + body, "plain").triangles, one);
  EXPECT_EQ(parse_off("OFF 3 1 0\n" + body, "same line").triangles, one);
  EXPECT_EQ(parse_off("OFF3 1 0\n" + body, "modelnet").triangles, one);             // ModelNet's glued header
  EXPECT_EQ(parse_off("# c\n\nOFF # c\n3 1\n" + body, "comments").triangles, one);  // no edge count
  EXPECT_EQ(parse_off("COFF\r\n3 1 0\r\n0 0 0 1 0 0 1\r\n1 0 0 1 0 0 1\r\n+0 1e0 0 1 0 0 1\r\n3 0 1 2 255 0 0",
                      "colours, CRLF, no final newline")
                .triangles,
            one);
  EXPECT_NE(error_of([&] { parse_off("OFF BINARY\n" + body, "b"); }).find("binary"), std::string::npos);
  EXPECT_NE(error_of([&] { parse_off("PLY\n3 1 0\n" + body, "h"); }).find("not an OFF file"), std::string::npos);
  EXPECT_NE(error_of([] { parse_off("", "e"); }).find("no OFF header"), std::string::npos);
  EXPECT_NE(error_of([] { parse_off("OFF\n", "e"); }).find("missing vertex and face counts"), std::string::npos);
}

TEST(MeshIo, OffPolygonsAreFanned) {
  const Mesh mesh = parse_off("OFF\n5 1 0\n0 0 0\n1 0 0\n2 1 0\n1 2 0\n0 1 0\n5 0 1 2 3 4\n", "pentagon");
  EXPECT_EQ(mesh.triangles, (std::vector<std::array<std::uint32_t, 3>>{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}}));
  EXPECT_EQ(mesh.vertices[2], Eigen::Vector3f(2, 1, 0));
}

TEST(MeshIo, OffErrorsNameTheLine) {
  const auto off_error = [](const std::string& text) { return error_of([&] { parse_off(text, "t.off"); }); };
  EXPECT_EQ(off_error("OFF\n3 1 0\n0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n"), "t.off:4: non-finite coordinate 'inf'");
  EXPECT_EQ(off_error("OFF\n3 1 0\n0 0 0\n1 1e999 0\n0 1 0\n3 0 1 2\n"), "t.off:4: non-finite coordinate '1e999'");
  EXPECT_EQ(off_error("OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n"), "t.off:4: vertex with fewer than 3 coordinates");
  EXPECT_EQ(off_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"),
            "t.off:6: face index -1 out of range (3 vertices)");
  EXPECT_EQ(off_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n"), "t.off:6: face lists fewer than its 3 indices");
  EXPECT_EQ(off_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 red\n"), "t.off:6: non-numeric value 'red'");
  EXPECT_EQ(off_error("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), "t.off:6: text ends after 1 of 2 faces");
  EXPECT_EQ(off_error("OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"), "t.off:2: no faces");
  EXPECT_EQ(off_error("OFF\n-3 1 0\n"), "t.off:2: bad vertex count '-3'");
  EXPECT_EQ(off_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3000000000 0 1 2\n"),
            "t.off:6: face lists fewer than its 3000000000 indices");
  static constexpr char kNul[] = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1\0 0\n3 0 1 2\n";
  EXPECT_EQ(off_error(std::string(kNul, sizeof kNul - 1)), "t.off: contains NUL bytes (binary data?)");
}

TEST(MeshIo, OffHugeCountsFailBeforeAllocating) {
  // 10^12 vertices would need terabytes; the check against the text's size comes first.
  const std::string message = error_of([] { parse_off("OFF\n1000000000000 1000000000000 0\n0 0 0\n", "huge"); });
  EXPECT_EQ(message,
            "huge:2: counts of 1000000000000 vertices and 1000000000000 faces cannot fit in the "
            "remaining 6 bytes");
  EXPECT_NE(error_of([] { parse_off("OFF\n99999999999999999999 1 0\n", "overflow"); }).find("bad vertex count"),
            std::string::npos);
}

TEST(MeshIo, ObjErrorsNameTheLine) {
  const auto obj_error = [](const std::string& text) { return error_of([&] { parse_obj(text, "t.obj"); }); };
  EXPECT_EQ(obj_error("v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n"), "t.obj:2: non-finite coordinate 'nan'");
  EXPECT_EQ(obj_error("v 0 0 0\nv 1 0x1p3 0\n"), "t.obj:2: non-numeric vertex value '0x1p3'");
  EXPECT_EQ(obj_error("v 0 0 0\nv 1 0\n"), "t.obj:2: vertex with fewer than 3 coordinates");
  EXPECT_EQ(obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n"), "t.obj:4: face index 0 (OBJ counts from 1)");
  EXPECT_EQ(obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n"), "t.obj:4: non-numeric face index 'x'");
  EXPECT_EQ(obj_error("v 0 0 0\nv 1 0 0\nf -3 -2 -1\nv 0 1 0\n"),
            "t.obj:3: relative face index -3 before the first vertex");
  EXPECT_EQ(obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\nv 1 1 1\nf 1 2 9\n"),
            "t.obj:6: face index 9 out of range (4 vertices)");
  // atoi would wrap 4294967297 to 1; it must be refused, not read as vertex 1.
  EXPECT_EQ(obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 4294967297 2 3\n"), "t.obj:4: face index 4294967297 out of range");
  EXPECT_EQ(obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/ 2 3\n"), "t.obj:4: malformed face vertex '1/'");
  EXPECT_EQ(obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/0 2 3\n"), "t.obj:4: malformed face vertex '1/0'");
  EXPECT_EQ(obj_error(""), "t.obj: no faces (or only degenerate ones)");
}

TEST(MeshIo, WriteObjRoundTripsExactly) {
  Mesh mesh;
  mesh.vertices = {{0.1f, -2.5e-7f, 3.0f}, {1.0f / 3.0f, 1e20f, -0.0f}, {-7.25f, 0.5f, 123456.789f}};
  mesh.triangles = {{0, 1, 2}, {2, 1, 0}};
  const auto dir = scratch("write");
  write_obj(dir / "out.obj", mesh);
  const Mesh back = load_mesh(dir / "out.obj");
  EXPECT_EQ(back.vertices, mesh.vertices);  // shortest round-trip floats: bit exact
  EXPECT_EQ(back.triangles, mesh.triangles);

  EXPECT_NE(error_of([&] { write_obj(dir / "no_such_dir" / "out.obj", mesh); }).find("cannot open for writing"),
            std::string::npos);
  mesh.triangles.push_back({0, 1, 3});
  EXPECT_NE(error_of([&] { write_obj(dir / "bad.obj", mesh); }).find("out of range"), std::string::npos);
}

TEST(MeshIo, MutatedFixturesParseOrThrowDataError) {
  // A small deterministic fuzz: random byte edits of the fixtures either parse into a
  // consistent mesh or throw DataError; anything else (a crash, another exception) fails.
  std::string sources[2];
  const char* files[2] = {"mesh_quads.obj", "mesh_cube.off"};
  for (int s = 0; s < 2; ++s) {
    std::ifstream in(kFiles / files[s], std::ios::binary);
    sources[s].assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const std::string alphabet = "0123456789 -+.eE/#\n\rvfOFnai\t";
  Rng rng(1234);
  int parsed = 0;
  for (int iteration = 0; iteration < 2000; ++iteration) {
    const int s = iteration % 2;
    std::string text = sources[s];
    const int edits = 1 + static_cast<int>(rng.below(4));
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = rng.below(static_cast<std::uint32_t>(text.size()));
      switch (rng.below(3)) {
        case 0: text[at] = alphabet[rng.below(static_cast<std::uint32_t>(alphabet.size()))]; break;
        case 1: text.erase(at, 1 + rng.below(8)); break;
        default: text.insert(at, 1, alphabet[rng.below(static_cast<std::uint32_t>(alphabet.size()))]); break;
      }
    }
    try {
      const Mesh mesh = s == 0 ? parse_obj(text, "fuzz") : parse_off(text, "fuzz");
      ASSERT_FALSE(mesh.triangles.empty());
      for (const auto& t : mesh.triangles) {
        for (auto v : t) ASSERT_LT(v, mesh.vertices.size());
        ASSERT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
      }
      for (const auto& v : mesh.vertices) ASSERT_TRUE(v.allFinite());
      ++parsed;
    } catch (const DataError&) {
    }
  }
  // Both outcomes must occur, or the edits are too mild or too harsh to test anything.
  EXPECT_GT(parsed, 100);
  EXPECT_LT(parsed, 1900);
}

}  // namespace
}  // namespace ptn::data
