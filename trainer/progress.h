// A progress line for long commands: count, rate, ETA, and whatever the caller adds
// (a loss, an error count). On a terminal it redraws one line; otherwise (logs, CI)
// it prints a line every few seconds, so output stays readable either way.
#pragma once

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

namespace ptn {

class Progress {
 public:
  // `what` names the task ("chair train"), `unit` the things counted ("objects"); a null
  // `out` draws nothing (the ranks of a parallel run other than rank 0).
  Progress(std::string what, std::uint64_t total, std::string unit, std::FILE* out = stderr);
  // Sets the count done so far and redraws if due; `extra` is appended to the line.
  void update(std::uint64_t done, const std::string& extra = {});
  // Draws the final line (rate over the whole run) and ends it.
  void finish(const std::string& extra = {});
  // The task stops `seconds` from now at the latest (a time limit): the ETA is no later.
  void set_time_limit(double seconds);

  // Seconds left: at the rate so far, or until the time limit where that comes first;
  // NaN before any progress and without a limit.
  static double eta_seconds(std::uint64_t done, std::uint64_t total, double elapsed, double limit = NAN);

  // "1h02m", "3m07s", "12s".
  static std::string format_duration(double seconds);

 private:
  void draw(bool final, const std::string& extra);

  std::string what_, unit_;
  std::uint64_t total_, done_ = 0;
  std::FILE* out_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_draw_;
  double limit_ = NAN;  // seconds after start_
  bool finished_ = false;
};

}  // namespace ptn
