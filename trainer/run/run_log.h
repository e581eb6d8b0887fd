// A run's log.jsonl (one JSON object a line: step, loss, proj, vol, val_iou, seconds)
// and the loss curve drawn from it (loss.png).
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace ptn::run {

struct LogLine {
  std::uint64_t step = 0;
  double loss = NAN, proj = NAN, vol = NAN, val_iou = NAN, seconds = 0;
};

// The log's lines up to step `up_to` (later ones were written after the checkpoint a
// resumed run starts from); unreadable lines are skipped.
std::vector<LogLine> read_log(const std::filesystem::path& path, std::uint64_t up_to);
// Appends one line.
void append_log(const std::filesystem::path& path, const LogLine& line);
// Replaces the file at `path` by `text` through a temporary file and a rename, so that a kill
// at any moment leaves the old file or the new one; throws naming the file when it cannot.
void replace_file(const std::filesystem::path& path, const std::string& text);
// Replaces the log by `lines` (replace_file).
void rewrite_log(const std::filesystem::path& path, const std::vector<LogLine>& lines);
// The training loss (log scale) and, below it, the validation IoU, as a PNG.
void write_loss_curve(const std::filesystem::path& path, const std::vector<LogLine>& log);

}  // namespace ptn::run
