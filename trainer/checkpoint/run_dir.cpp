#include "trainer/checkpoint/run_dir.h"

#include <algorithm>
#include <cstdio>
#include <system_error>

#include "trainer/checkpoint/error.h"
#include "trainer/checkpoint/file.h"

namespace ptn::ckpt {
namespace {

constexpr std::string_view kPrefix = "step-";
constexpr std::string_view kSuffix = ".safetensors";
constexpr std::size_t kDigits = 8;

}  // namespace

std::filesystem::path checkpoint_path(const std::filesystem::path& run_dir, std::uint64_t step) {
  if (step > kMaxCheckpointStep)
    throw CheckpointError(run_dir.string() + ": step " + std::to_string(step) + " does not fit the 8-digit name (max " +
                          std::to_string(kMaxCheckpointStep) + ")");
  char digits[24];  // room for any u64, though step has at most 8 digits here
  std::snprintf(digits, sizeof digits, "%08llu", static_cast<unsigned long long>(step));
  return run_dir / (std::string(kPrefix) + digits + std::string(kSuffix));
}

std::optional<std::uint64_t> checkpoint_step(const std::filesystem::path& file) {
  const std::string name = file.filename().string();
  if (name.size() != kPrefix.size() + kDigits + kSuffix.size()) return std::nullopt;
  if (name.compare(0, kPrefix.size(), kPrefix) != 0) return std::nullopt;
  if (name.compare(kPrefix.size() + kDigits, kSuffix.size(), kSuffix) != 0) return std::nullopt;
  std::uint64_t step = 0;
  for (std::size_t i = kPrefix.size(); i < kPrefix.size() + kDigits; ++i) {
    if (name[i] < '0' || name[i] > '9') return std::nullopt;
    step = step * 10 + static_cast<std::uint64_t>(name[i] - '0');
  }
  return step;
}

std::vector<std::filesystem::path> list_checkpoints(const std::filesystem::path& run_dir) {
  std::error_code ec;
  const auto status = std::filesystem::status(run_dir, ec);
  if (status.type() == std::filesystem::file_type::not_found) return {};
  if (ec) throw CheckpointError(run_dir.string() + ": cannot list checkpoints: " + ec.message());
  if (!std::filesystem::is_directory(status)) throw CheckpointError(run_dir.string() + ": not a directory");

  std::vector<std::pair<std::uint64_t, std::filesystem::path>> found;
  std::filesystem::directory_iterator it(run_dir, ec);
  for (; !ec && it != std::filesystem::directory_iterator(); it.increment(ec)) {
    const auto step = checkpoint_step(it->path());
    if (!step) continue;
    std::error_code type_ec;
    if (!it->is_regular_file(type_ec)) continue;  // a directory or dangling link of that name
    found.emplace_back(*step, it->path());
  }
  if (ec) throw CheckpointError(run_dir.string() + ": cannot list checkpoints: " + ec.message());
  std::sort(found.begin(), found.end());
  std::vector<std::filesystem::path> out;
  out.reserve(found.size());
  for (auto& [step, path] : found) out.push_back(std::move(path));
  return out;
}

LatestCheckpoint latest_checkpoint(const std::filesystem::path& run_dir) {
  const std::vector<std::filesystem::path> files = list_checkpoints(run_dir);
  LatestCheckpoint latest;
  for (auto it = files.rbegin(); it != files.rend(); ++it) {
    try {
      latest.checkpoint = read_checkpoint(*it);
    } catch (const CheckpointError& e) {
      latest.skipped.emplace_back(e.what());
      continue;
    }
    latest.path = *it;
    latest.step = *checkpoint_step(*it);
    break;
  }
  return latest;
}

}  // namespace ptn::ckpt
