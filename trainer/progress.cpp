#include "trainer/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace ptn {

Progress::Progress(std::string what, std::uint64_t total, std::string unit, std::FILE* out)
    : what_(std::move(what)),
      unit_(std::move(unit)),
      total_(total),
      out_(out),
      tty_(out && isatty(fileno(out)) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

std::string Progress::format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const auto s = static_cast<std::uint64_t>(std::llround(seconds));
  char text[32];
  if (s >= 3600)
    std::snprintf(text, sizeof text, "%lluh%02llum", static_cast<unsigned long long>(s / 3600),
                  static_cast<unsigned long long>(s / 60 % 60));
  else if (s >= 60)
    std::snprintf(text, sizeof text, "%llum%02llus", static_cast<unsigned long long>(s / 60),
                  static_cast<unsigned long long>(s % 60));
  else
    std::snprintf(text, sizeof text, "%llus", static_cast<unsigned long long>(s));
  return text;
}

void Progress::set_time_limit(double seconds) {
  limit_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count() + seconds;
}

double Progress::eta_seconds(std::uint64_t done, std::uint64_t total, double elapsed, double limit) {
  const double by_rate = done > 0 && elapsed > 0 ? double(total - std::min(done, total)) * elapsed / double(done) : NAN;
  if (std::isnan(limit)) return by_rate;
  const double left = std::max(0.0, limit - elapsed);
  return std::isnan(by_rate) ? left : std::min(by_rate, left);
}

void Progress::update(std::uint64_t done, const std::string& extra) {
  done_ = std::min(done, total_);
  const auto now = std::chrono::steady_clock::now();
  // A terminal redraws 10 times a second; a log gets a line every 5 seconds.
  const auto every = tty_ ? std::chrono::milliseconds(100) : std::chrono::milliseconds(5000);
  if (now - last_draw_ < every) return;
  last_draw_ = now;
  draw(false, extra);
}

void Progress::finish(const std::string& extra) {
  if (finished_) return;
  finished_ = true;
  draw(true, extra);
}

void Progress::draw(bool final, const std::string& extra) {
  if (!out_) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? done_ / elapsed : 0;
  // Appends piece by piece: GCC 12 warns falsely (-Wrestrict) on chains of operator+.
  std::string line = what_;
  line.push_back(' ');
  if (tty_) {
    constexpr int kWidth = 24;
    const int filled = total_ ? static_cast<int>(kWidth * done_ / total_) : kWidth;
    line.push_back('[');
    line.append(filled, '#').append(kWidth - filled, '.').append("] ");
  }
  char counts[160];
  std::snprintf(counts, sizeof counts, "%llu/%llu %s, %.1f %s/s", static_cast<unsigned long long>(done_),
                static_cast<unsigned long long>(total_), unit_.c_str(), rate, unit_.c_str());
  line += counts;
  if (final)
    line.append(", took ").append(format_duration(elapsed));
  else if (const double eta = eta_seconds(done_, total_, elapsed, limit_); !std::isnan(eta))
    line.append(", ETA ").append(format_duration(eta));
  if (!extra.empty()) line.append(", ").append(extra);
  if (tty_) {
    std::fprintf(out_, "\r%s\033[K%s", line.c_str(), final ? "\n" : "");
  } else {
    std::fprintf(out_, "%s\n", line.c_str());
  }
  std::fflush(out_);
}

}  // namespace ptn
