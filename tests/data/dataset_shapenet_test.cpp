// Finding models: a fake ShapeNetCore tree (v1 and v2 models, with and without
// taxonomy.json, an all.csv), mesh folders and lists, and the hash split.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "error_of.h"
#include "temp_dir.h"
#include "trainer/data/dataset/shapenet.h"
#include "trainer/data/error.h"
#include "trainer/data/rng.h"

namespace ptn::data {
namespace {

namespace fs = std::filesystem;

void touch(const fs::path& p, const std::string& text = "v 0 0 0\n") {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// <root>/03001627: a1 (v2), b2 (v1), c3 (no mesh); 02691156: p1 (v2); 04379243: t1 (v1);
// 02808440 (not one of the paper's 13): u1 (v2); plus files and folders that are not synsets.
struct FakeShapeNet {
  TempDir dir{"ptn_shapenet"};
  fs::path root;
  FakeShapeNet() : root(dir.path / "ShapeNetCore") {
    touch(root / "03001627" / "a1" / "models" / "model_normalized.obj");
    touch(root / "03001627" / "b2" / "model.obj");
    fs::create_directories(root / "03001627" / "c3" / "images");
    touch(root / "03001627" / "notes.txt");
    touch(root / "02691156" / "p1" / "models" / "model_normalized.obj");
    touch(root / "04379243" / "t1" / "model.obj");
    touch(root / "02808440" / "u1" / "models" / "model_normalized.obj");
    touch(root / "README.txt");
    fs::create_directories(root / "screenshots");
  }
};

std::vector<std::string> ids(const std::vector<ModelEntry>& models) {
  std::vector<std::string> out;
  for (const auto& m : models) out.push_back(m.synset + "/" + m.model_id);
  return out;
}

TEST(DatasetShapeNet, FindsV1AndV2ModelsSortedWithTheirAxes) {
  FakeShapeNet fake;
  const ShapeNetScan scan = scan_shapenet(fake.root);
  EXPECT_EQ(ids(scan.models),
            (std::vector<std::string>{"02691156/p1", "02808440/u1", "03001627/a1", "03001627/b2", "04379243/t1"}));
  ASSERT_EQ(scan.skipped.size(), 1u);
  EXPECT_NE(scan.skipped[0].find("c3"), std::string::npos);
  const ModelEntry& a1 = scan.models[2];
  EXPECT_EQ(a1.layout, "v2");
  EXPECT_EQ(a1.mesh, fake.root / "03001627" / "a1" / "models" / "model_normalized.obj");
  EXPECT_EQ(a1.up, "+y");
  EXPECT_EQ(a1.front, "-z");
  EXPECT_EQ(a1.category, "chair");
  const ModelEntry& b2 = scan.models[3];
  EXPECT_EQ(b2.layout, "v1");
  EXPECT_EQ(b2.mesh, fake.root / "03001627" / "b2" / "model.obj");
  EXPECT_EQ(b2.up, "+y");
  EXPECT_EQ(b2.front, "+x");
  EXPECT_EQ(scan.models[0].category, "airplane");  // built-in table, first word
  EXPECT_EQ(scan.models[1].category, "02808440");  // not in the built-in table: the id
  ASSERT_EQ(scan.categories.size(), 4u);
  EXPECT_EQ(scan.categories[0].name, "airplane,aeroplane,plane");
  // Deterministic: the same scan twice gives the same entries and splits.
  const ShapeNetScan again = scan_shapenet(fake.root);
  ASSERT_EQ(ids(again.models), ids(scan.models));
  for (std::size_t i = 0; i < scan.models.size(); ++i) EXPECT_EQ(again.models[i].split, scan.models[i].split);
}

TEST(DatasetShapeNet, SelectsBySynsetIdOrAnyWordOfTheName) {
  FakeShapeNet fake;
  ShapeNetOptions o;
  o.select = {"chair"};
  EXPECT_EQ(ids(scan_shapenet(fake.root, o).models), (std::vector<std::string>{"03001627/a1", "03001627/b2"}));
  o.select = {"Aeroplane", "04379243"};
  EXPECT_EQ(ids(scan_shapenet(fake.root, o).models), (std::vector<std::string>{"02691156/p1", "04379243/t1"}));
  o.select = {"sofa"};  // one of the 13, but not under this root
  const std::string e = error_of([&] { scan_shapenet(fake.root, o); });
  EXPECT_NE(e.find("no synset matches 'sofa'"), std::string::npos) << e;
  EXPECT_NE(e.find("03001627 chair"), std::string::npos) << e;
  EXPECT_NE(e.find("02691156 airplane"), std::string::npos) << e;
  EXPECT_NE(error_of([&] { scan_shapenet(fake.root / "nope"); }).find("not a directory"), std::string::npos);
  EXPECT_NE(error_of([&] { scan_shapenet(fake.root / "screenshots"); }).find("no synset folders"), std::string::npos);
}

TEST(DatasetShapeNet, NamesComeFromTaxonomyJsonWhenPresent) {
  FakeShapeNet fake;
  touch(fake.root / "taxonomy.json", R"([
    {"synsetId": "02808440", "name": "bathtub,bathing tub,bath,tub", "children": ["03201208"], "numInstances": 857},
    {"synsetId": "03201208", "name": "dining table,board", "children": [], "numInstances": 5},
    {"synsetId": "03001627", "name": "chair", "children": [], "numInstances": 6778},
    {"synsetId": "04379243", "name": "table", "children": ["03201208"], "numInstances": 8436}
  ])");
  ShapeNetOptions o;
  o.select = {"tub"};
  const ShapeNetScan tub = scan_shapenet(fake.root, o);
  EXPECT_EQ(ids(tub.models), (std::vector<std::string>{"02808440/u1"}));
  EXPECT_EQ(tub.models[0].category, "bathtub");
  // Not in this taxonomy: the synset id names it.
  EXPECT_EQ(scan_shapenet(fake.root).models[0].category, "02691156");
  o.select = {"board"};  // a child synset without a folder under the root
  EXPECT_NE(error_of([&] { scan_shapenet(fake.root, o); }).find("no synset matches 'board'"), std::string::npos);

  touch(fake.root / "taxonomy.json", R"([{"synsetId": "03001627"}])");
  EXPECT_NE(error_of([&] { scan_shapenet(fake.root); }).find("entry 0 lacks"), std::string::npos);
  touch(fake.root / "taxonomy.json", "[{\"synsetId\": ");
  EXPECT_NE(error_of([&] { scan_shapenet(fake.root); }).find("invalid JSON"), std::string::npos);
  touch(fake.root / "taxonomy.json", std::string(100000, '[') + std::string(100000, ']'));
  EXPECT_NE(error_of([&] { scan_shapenet(fake.root); }).find("nested deeper"), std::string::npos);
}

TEST(DatasetShapeNet, AnOfficialSplitFileDecidesAndDropsUnlistedModels) {
  FakeShapeNet fake;
  const fs::path csv = fake.dir.path / "all.csv";
  // As ShapeNet ships it: synset ids without their leading zero, Windows line ends.
  touch(csv,
        "id,synsetId,subSynsetId,modelId,split\r\n"
        "1,3001627,3001627,a1,test\r\n"
        "2,3001627,3001627,b2,val\r\n"
        "3,2691156,2691156,p1,train\r\n"
        "4,4379243,4379243,zz,test\r\n");
  ShapeNetOptions o;
  o.split.split_file = csv;
  const ShapeNetScan scan = scan_shapenet(fake.root, o);
  EXPECT_EQ(ids(scan.models), (std::vector<std::string>{"02691156/p1", "03001627/a1", "03001627/b2"}));
  EXPECT_EQ(scan.models[0].split, Split::Train);
  EXPECT_EQ(scan.models[1].split, Split::Test);
  EXPECT_EQ(scan.models[2].split, Split::Val);
  EXPECT_EQ(scan.skipped.size(), 3u);  // c3 (no mesh), t1 and u1 (not listed)

  touch(csv, "id,synsetId,subSynsetId,modelId,split\n1,3001627,3001627,a1,holdout\n");
  EXPECT_NE(error_of([&] { scan_shapenet(fake.root, o); }).find("all.csv:2: unknown split 'holdout'"),
            std::string::npos);
  touch(csv, "id,synsetId,subSynsetId,modelId,split\n1,3001627,a1\n");
  EXPECT_NE(error_of([&] { scan_shapenet(fake.root, o); }).find("all.csv:2: 3 fields"), std::string::npos);
  touch(csv, "id,modelId\n");
  EXPECT_NE(error_of([&] { scan_shapenet(fake.root, o); }).find("no 'synsetId' column"), std::string::npos);
}

TEST(DatasetSplit, Fnv1aMatchesItsReferenceValues) {
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ULL);
}

// 10k ids: shares within 0.015 of the asked ones (binomial sigma is 0.004).
TEST(DatasetSplit, HashSplitIsNear80To20AndDeterministic) {
  Rng rng(1);
  for (int kind = 0; kind < 2; ++kind) {
    int test = 0, val = 0, test3 = 0;
    for (int i = 0; i < 10000; ++i) {
      std::string id;
      if (kind == 0) {  // ShapeNet-like: 32 hex digits
        const char* hex = "0123456789abcdef";
        for (int c = 0; c < 32; ++c) id += hex[rng.below(16)];
      } else {  // sequential names, differing only in their last characters
        char buf[32];
        std::snprintf(buf, sizeof buf, "chair_%05d", i);
        id = buf;
      }
      const Split s = hash_split(id, 0.2, 0.0);
      EXPECT_EQ(hash_split(id, 0.2, 0.0), s);
      test += s == Split::Test;
      EXPECT_NE(s, Split::Val);
      const Split s3 = hash_split(id, 0.2, 0.1);
      test3 += s3 == Split::Test;
      val += s3 == Split::Val;
      if (s == Split::Test) {
        EXPECT_EQ(s3, Split::Test);  // adding a val share keeps the test set
      }
    }
    EXPECT_NEAR(test / 10000.0, 0.2, 0.015) << kind;
    EXPECT_EQ(test3, test);
    EXPECT_NEAR(val / 10000.0, 0.1, 0.015) << kind;
  }
  EXPECT_EQ(hash_split("anything", 0.0, 0.0), Split::Train);
  EXPECT_EQ(hash_split("anything", 1.0, 0.0), Split::Test);
}

TEST(DatasetMeshInputs, ScansAFolderRecursivelyWithUniqueIds) {
  TempDir dir{"ptn_shapenet"};
  touch(dir.path / "b" / "chair.OBJ");
  touch(dir.path / "a" / "chair.obj");
  touch(dir.path / "b" / "x.off");
  touch(dir.path / "b" / "deep" / "chair_2.obj");
  touch(dir.path / "c" / "readme.txt");
  const auto models = scan_mesh_inputs(dir.path);
  ASSERT_EQ(models.size(), 4u);
  EXPECT_EQ(models[0].mesh, dir.path / "a" / "chair.obj");
  EXPECT_EQ(models[0].model_id, "chair");
  EXPECT_EQ(models[0].category, "a");
  EXPECT_EQ(models[1].mesh, dir.path / "b" / "chair.OBJ");
  EXPECT_EQ(models[1].model_id, "chair_2");
  EXPECT_EQ(models[2].mesh, dir.path / "b" / "deep" / "chair_2.obj");
  EXPECT_EQ(models[2].model_id, "chair_2_2");  // "chair_2" was taken
  EXPECT_EQ(models[3].model_id, "x");
  EXPECT_EQ(models[3].category, "b");
  for (const auto& m : models) {
    EXPECT_EQ(m.layout, "mesh");
    EXPECT_EQ(m.split, hash_split(m.model_id, 0.2, 0.0));
  }
  TempDir empty{"ptn_shapenet"};
  EXPECT_NE(error_of([&] { scan_mesh_inputs(empty.path); }).find("no .obj or .off meshes"), std::string::npos);
}

TEST(DatasetMeshInputs, ReadsAListFileRelativeToItsFolder) {
  TempDir dir{"ptn_shapenet"};
  touch(dir.path / "m" / "cube.obj");
  touch(dir.path / "m" / "ball.off");
  touch(dir.path / "inputs.txt",
        "# my meshes\nm/cube.obj\n\n  m/ball.off  \n" + (dir.path / "m" / "cube.obj").string() + "\n");
  const auto models = scan_mesh_inputs(dir.path / "inputs.txt");
  ASSERT_EQ(models.size(), 3u);
  EXPECT_EQ(models[0].mesh, dir.path / "m" / "cube.obj");
  EXPECT_EQ(models[1].model_id, "ball");
  EXPECT_EQ(models[2].model_id, "cube_2");
  EXPECT_EQ(models[2].category, "m");
  touch(dir.path / "bad.txt", "m/cube.obj\nm/gone.obj\n");
  EXPECT_NE(error_of([&] { scan_mesh_inputs(dir.path / "bad.txt"); }).find("bad.txt:2: "), std::string::npos);
  EXPECT_NE(error_of([&] { scan_mesh_inputs(dir.path / "none"); }).find("neither a directory nor a list"),
            std::string::npos);
}

}  // namespace
}  // namespace ptn::data
