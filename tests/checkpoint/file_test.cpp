#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <fstream>

#include "tests/checkpoint/helpers.h"
#include "tests/data/temp_dir.h"
#include "trainer/checkpoint/file.h"
#include "trainer/checkpoint/safetensors.h"

namespace ptn::ckpt {
namespace {

namespace fs = std::filesystem;
using test::expect_error;

std::vector<std::uint8_t> slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void spit(const fs::path& p, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(p, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

Checkpoint checkpoint_of(float value, std::size_t n = 16) {
  Checkpoint c;
  c.tensors["w"] = TensorData::from_f32(std::vector<float>(n, value), {n});
  c.metadata["value"] = std::to_string(value);
  return c;
}

// Lowers the process's file-size limit, so that writes past it fail with EFBIG as they would
// on a full disk (SIGXFSZ ignored meanwhile); restores both on scope exit.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &old_);
    old_handler_ = signal(SIGXFSZ, SIG_IGN);
    rlimit r = old_;
    r.rlim_cur = bytes;
    ok_ = setrlimit(RLIMIT_FSIZE, &r) == 0;
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &old_);
    signal(SIGXFSZ, old_handler_);
  }
  bool ok() const { return ok_; }

 private:
  rlimit old_{};
  void (*old_handler_)(int) = nullptr;
  bool ok_ = false;
};

TEST(CheckpointFile, WriteThenReadRoundTrips) {
  data::TempDir dir("ptn_ckpt");
  const fs::path p = dir.path / "step-00000001.safetensors";
  const Checkpoint c = checkpoint_of(0.5f);
  write_checkpoint(p, c);
  EXPECT_EQ(slurp(p), encode_checkpoint(c, "x"));
  EXPECT_FALSE(fs::exists(temp_path(p)));
  const Checkpoint back = read_checkpoint(p);
  EXPECT_EQ(back.f32("w"), std::vector<float>(16, 0.5f));
  EXPECT_EQ(back.meta("value"), c.metadata.at("value"));
  // Overwriting replaces the file.
  write_checkpoint(p, checkpoint_of(2.0f, 3));
  EXPECT_EQ(read_checkpoint(p).f32("w"), std::vector<float>(3, 2.0f));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path), fs::directory_iterator()), 1);
}

TEST(CheckpointFile, UnwritableDirectoryThrowsAndCreatesNothing) {
  data::TempDir dir("ptn_ckpt");
  const fs::path blocker = dir.path / "not-a-dir";
  spit(blocker, {1, 2, 3});
  const fs::path p = blocker / "step-00000001.safetensors";  // parent is a regular file, even for root
  expect_error([&] { write_checkpoint(p, checkpoint_of(1.0f)); }, {p.string() + ": cannot create", "Not a directory"});
  EXPECT_EQ(slurp(blocker), (std::vector<std::uint8_t>{1, 2, 3}));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path), fs::directory_iterator()), 1);
}

TEST(CheckpointFile, ReadOnlyDirectoryKeepsTheOldFile) {
  if (geteuid() == 0) GTEST_SKIP() << "root writes through directory permissions; covered by the tests beside";
  data::TempDir dir("ptn_ckpt");
  const fs::path p = dir.path / "c.safetensors";
  write_checkpoint(p, checkpoint_of(1.0f));
  const std::vector<std::uint8_t> before = slurp(p);
  fs::permissions(dir.path, fs::perms::owner_read | fs::perms::owner_exec);
  EXPECT_THROW(write_checkpoint(p, checkpoint_of(2.0f)), CheckpointError);
  fs::permissions(dir.path, fs::perms::owner_all);
  EXPECT_EQ(slurp(p), before);
  EXPECT_FALSE(fs::exists(temp_path(p)));
}

TEST(CheckpointFile, FullDiskKeepsTheOldFileAndRemovesTheTemp) {
  data::TempDir dir("ptn_ckpt");
  const fs::path p = dir.path / "step-00000002.safetensors";
  write_checkpoint(p, checkpoint_of(1.0f));
  const std::vector<std::uint8_t> before = slurp(p);
  {
    FileSizeLimit limit(4096);
    ASSERT_TRUE(limit.ok());
    expect_error([&] { write_checkpoint(p, checkpoint_of(3.0f, 10000)); },
                 {p.string() + ": cannot write " + temp_path(p).string(), "File too large"});
  }
  EXPECT_EQ(slurp(p), before);
  EXPECT_FALSE(fs::exists(temp_path(p)));
  EXPECT_NO_THROW(read_checkpoint(p));
}

TEST(CheckpointFile, StaleTempFilesAndLinksAreReplacedNotFollowed) {
  data::TempDir dir("ptn_ckpt");
  const fs::path p = dir.path / "c.safetensors";
  const fs::path victim = dir.path / "victim";
  spit(victim, {7, 7, 7});
  fs::create_symlink(victim, temp_path(p));  // as if left behind at the temporary name
  write_checkpoint(p, checkpoint_of(4.0f));
  EXPECT_EQ(slurp(victim), (std::vector<std::uint8_t>{7, 7, 7}));
  EXPECT_FALSE(fs::exists(fs::symlink_status(temp_path(p))));
  EXPECT_EQ(read_checkpoint(p).f32("w")[0], 4.0f);

  spit(temp_path(p), {1, 2});  // a half-written file from a crash
  write_checkpoint(p, checkpoint_of(5.0f));
  EXPECT_FALSE(fs::exists(temp_path(p)));
  EXPECT_EQ(read_checkpoint(p).f32("w")[0], 5.0f);
}

TEST(CheckpointFile, FailedRenameRemovesTheTemp) {
  data::TempDir dir("ptn_ckpt");
  const fs::path p = dir.path / "c.safetensors";
  fs::create_directory(p);
  fs::create_directory(p / "keep");  // a non-empty directory cannot be renamed over
  expect_error([&] { write_checkpoint(p, checkpoint_of(1.0f)); }, {"cannot rename"});
  EXPECT_FALSE(fs::exists(temp_path(p)));
  EXPECT_TRUE(fs::is_directory(p / "keep"));
}

TEST(CheckpointFile, InvalidCheckpointIsRejectedBeforeTouchingDisk) {
  data::TempDir dir("ptn_ckpt");
  const fs::path p = dir.path / "c.safetensors";
  write_checkpoint(p, checkpoint_of(1.0f));
  const std::vector<std::uint8_t> before = slurp(p);
  Checkpoint bad;
  bad.tensors["w"] = TensorData{"F32", {2}, {1, 2, 3}};
  expect_error([&] { write_checkpoint(p, bad); }, {p.string() + ": tensor 'w'"});
  EXPECT_EQ(slurp(p), before);
  EXPECT_FALSE(fs::exists(temp_path(p)));
}

TEST(CheckpointFile, ReadErrorsNameTheFile) {
  data::TempDir dir("ptn_ckpt");
  const fs::path missing = dir.path / "missing.safetensors";
  expect_error([&] { read_checkpoint(missing); }, {missing.string() + ": cannot open", "No such file"});
  expect_error([&] { read_checkpoint(dir.path); }, {dir.path.string() + ": not a regular file"});
  const fs::path junk = dir.path / "junk.safetensors";
  spit(junk, {1, 2, 3});
  expect_error([&] { read_checkpoint(junk); }, {junk.string() + ": file is 3 bytes, too short"});
}

}  // namespace
}  // namespace ptn::ckpt
