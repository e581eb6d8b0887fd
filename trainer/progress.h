// A progress line for long commands: count, rate, ETA, and whatever the caller adds
// (a loss, an error count). On a terminal it redraws one line; otherwise (logs, CI)
// it prints a line every few seconds, so output stays readable either way.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace ptn {

class Progress {
 public:
  // `what` names the task ("chair train"), `unit` the things counted ("objects").
  Progress(std::string what, std::uint64_t total, std::string unit, std::FILE* out = stderr);
  // Sets the count done so far and redraws if due; `extra` is appended to the line.
  void update(std::uint64_t done, const std::string& extra = {});
  // Draws the final line (rate over the whole run) and ends it.
  void finish(const std::string& extra = {});

  // "1h02m", "3m07s", "12s".
  static std::string format_duration(double seconds);

 private:
  void draw(bool final, const std::string& extra);

  std::string what_, unit_;
  std::uint64_t total_, done_ = 0;
  std::FILE* out_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_draw_;
  bool finished_ = false;
};

}  // namespace ptn
