#include <gtest/gtest.h>

#include <fstream>

#include "tests/checkpoint/helpers.h"
#include "tests/data/temp_dir.h"
#include "trainer/checkpoint/file.h"
#include "trainer/checkpoint/run_dir.h"
#include "trainer/checkpoint/safetensors.h"

namespace ptn::ckpt {
namespace {

namespace fs = std::filesystem;
using test::expect_error;

Checkpoint at_step(std::uint64_t step) {
  Checkpoint c;
  c.tensors["step"] = TensorData::from_u64({&step, 1}, {});
  c.metadata["step"] = std::to_string(step);
  return c;
}

void touch(const fs::path& p, const std::string& text = "x") { std::ofstream(p) << text; }

std::vector<std::string> names(const std::vector<fs::path>& paths) {
  std::vector<std::string> out;
  for (const fs::path& p : paths) out.push_back(p.filename().string());
  return out;
}

TEST(CheckpointRunDir, Names) {
  EXPECT_EQ(checkpoint_path("runs/a", 42), fs::path("runs/a/step-00000042.safetensors"));
  EXPECT_EQ(checkpoint_path("r", 99'999'999).filename(), "step-99999999.safetensors");
  expect_error([] { checkpoint_path("r", 100'000'000); }, {"step 100000000", "8-digit"});
  EXPECT_EQ(checkpoint_step("x/step-00000042.safetensors"), 42u);
  EXPECT_EQ(checkpoint_step("step-00000000.safetensors"), 0u);
  for (const char* other : {"step-42.safetensors", "step-000000042.safetensors", "step-0000004a.safetensors",
                            "step-00000042.safetensors.tmp", "step-00000042.safetensor", "Step-00000042.safetensors",
                            "step-+0000042.safetensors", "notes.txt", ""})
    EXPECT_FALSE(checkpoint_step(other).has_value()) << other;
}

TEST(CheckpointRunDir, ListsCheckpointsByStep) {
  data::TempDir dir("ptn_run");
  for (const std::uint64_t s : {30u, 2u, 100u}) write_checkpoint(checkpoint_path(dir.path, s), at_step(s));
  touch(dir.path / "step-00000200.safetensors.tmp");
  touch(dir.path / "step-7.safetensors");
  touch(dir.path / "log.txt");
  fs::create_directory(dir.path / "step-00000500.safetensors");
  EXPECT_EQ(names(list_checkpoints(dir.path)),
            (std::vector<std::string>{"step-00000002.safetensors", "step-00000030.safetensors",
                                      "step-00000100.safetensors"}));
  EXPECT_TRUE(list_checkpoints(dir.path / "no-such-run").empty());
  expect_error([&] { list_checkpoints(dir.path / "log.txt"); }, {"log.txt: not a directory"});
}

TEST(CheckpointRunDir, LatestSkipsCorruptNewerCheckpoints) {
  data::TempDir dir("ptn_run");
  for (const std::uint64_t s : {10u, 20u, 30u}) write_checkpoint(checkpoint_path(dir.path, s), at_step(s));
  // 30 cut short (as by a crash without the temp-file dance), 40 not a checkpoint at all.
  const fs::path p30 = checkpoint_path(dir.path, 30);
  fs::resize_file(p30, fs::file_size(p30) - 3);
  touch(checkpoint_path(dir.path, 40), "garbage!garbage!");
  touch(temp_path(checkpoint_path(dir.path, 50)), "half");

  const LatestCheckpoint latest = latest_checkpoint(dir.path);
  ASSERT_TRUE(latest.path.has_value());
  EXPECT_EQ(*latest.path, checkpoint_path(dir.path, 20));
  EXPECT_EQ(latest.step, 20u);
  EXPECT_EQ(latest.checkpoint.u64("step"), std::vector<std::uint64_t>{20});
  ASSERT_EQ(latest.skipped.size(), 2u);
  EXPECT_NE(latest.skipped[0].find("step-00000040.safetensors: header length"), std::string::npos) << latest.skipped[0];
  EXPECT_NE(latest.skipped[1].find("step-00000030.safetensors: "), std::string::npos) << latest.skipped[1];
  EXPECT_NE(latest.skipped[1].find("run past the"), std::string::npos) << latest.skipped[1];
}

TEST(CheckpointRunDir, LatestWithNothingUsable) {
  data::TempDir dir("ptn_run");
  LatestCheckpoint none = latest_checkpoint(dir.path);
  EXPECT_FALSE(none.path.has_value());
  EXPECT_TRUE(none.skipped.empty());
  touch(checkpoint_path(dir.path, 1), "");
  none = latest_checkpoint(dir.path);
  EXPECT_FALSE(none.path.has_value());
  ASSERT_EQ(none.skipped.size(), 1u);
  EXPECT_NE(none.skipped[0].find("too short"), std::string::npos);
  EXPECT_FALSE(latest_checkpoint(dir.path / "never-created").path.has_value());
}

}  // namespace
}  // namespace ptn::ckpt
