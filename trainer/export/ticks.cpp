#include "trainer/export/ticks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ptn::out {
namespace {

constexpr double kMantissas[3] = {1, 2, 5};

// The number of multiples of step in [lo, hi], allowing for rounding at both ends.
double count_multiples(double lo, double hi, double step) {
  const double eps = 1e-9;
  return std::floor(hi / step + eps) - std::ceil(lo / step - eps) + 1;
}

// The decimal exponent of |v| (v != 0), robust to log10 rounding at exact powers of ten.
int exponent10(double v) {
  if (!std::isfinite(v) || v == 0) return 0;
  int e = static_cast<int>(std::floor(std::log10(std::fabs(v))));
  if (std::fabs(v) >= std::pow(10.0, e + 1)) ++e;
  if (std::fabs(v) < std::pow(10.0, e)) --e;
  return e;
}

std::string format(double value, int decimals, bool scientific, int step_exp) {
  char buf[64];
  if (!scientific) {
    std::snprintf(buf, sizeof buf, "%.*f", std::max(decimals, 0), value);
    return buf;
  }
  const int e = exponent10(value);
  // The mantissa needs the digits down to the step's decade.
  const int digits = std::clamp(e - step_exp, 0, 15);
  double m = value / std::pow(10.0, e);
  std::snprintf(buf, sizeof buf, "%.*f", digits, m);
  if (std::fabs(std::atof(buf)) >= 10) {  // rounding carried into the next decade: 9.99 -> 10
    m /= 10;
    std::snprintf(buf, sizeof buf, "%.*f", digits, m);
    return std::string(buf) + "e" + std::to_string(e + 1);
  }
  return std::string(buf) + "e" + std::to_string(e);
}

}  // namespace

double nice_step(double lo, double hi, int max_ticks) {
  max_ticks = std::max(max_ticks, 2);
  // Halved first so that a span like 1e308 - (-1e308) does not overflow.
  const double half_span = hi / 2 - lo / 2;
  int k = exponent10(std::max(half_span / max_ticks * 2, 1e-300)) - 1;
  for (;; ++k) {  // ends within a few decades: the count falls tenfold per decade
    for (double m : kMantissas) {
      const double step = m * std::pow(10.0, k);
      if (std::isinf(step) || count_multiples(lo, hi, step) <= max_ticks) return step;
    }
  }
}

Ticks ticks_at(double lo, double hi, double step) {
  Ticks t;
  t.step = step;
  const double eps = 1e-9;
  const double first = std::ceil(lo / t.step - eps), last = std::floor(hi / t.step + eps);
  for (double k = first; k <= last && t.values.size() < 10000; ++k) {
    const double v = k * t.step;
    t.values.push_back(v == 0 ? 0.0 : v);  // no -0
  }
  return t;
}

Ticks linear_ticks(double lo, double hi, int max_ticks) { return ticks_at(lo, hi, nice_step(lo, hi, max_ticks)); }

Ticks log_ticks(double lo, double hi, int max_ticks) {
  max_ticks = std::max(max_ticks, 2);
  const int e_lo = exponent10(lo), e_hi = exponent10(hi);
  const double eps = 1e-9;
  // Powers of ten inside the range, every m-th decade.
  const int first = std::pow(10.0, e_lo) >= lo * (1 - eps) ? e_lo : e_lo + 1;
  const int decades = e_hi - first + 1;
  Ticks t125;  // the 1-2-5 values in range
  t125.log = true;
  t125.step = 10;
  for (int e = e_lo; e <= e_hi; ++e)
    for (double m : kMantissas) {
      const double v = m * std::pow(10.0, e);
      if (v >= lo * (1 - eps) && v <= hi * (1 + eps)) t125.values.push_back(v);
    }
  // Under three decades, powers of ten alone say too little: the 1-2-5 values, if they fit.
  const bool fits125 = t125.values.size() >= 2 && t125.values.size() <= std::size_t(max_ticks);
  if (decades >= 2 && !(decades < 3 && fits125)) {
    int m = 1;  // decades between ticks: 1, 2, 5, 10, 20, ...
    for (int k = 1; (decades - 1) / m + 1 > max_ticks; ++k) m = int(kMantissas[k % 3] * std::pow(10.0, k / 3));
    Ticks t;
    t.log = true;
    t.step = std::pow(10.0, m);
    for (int e = first; e <= e_hi; e += m) t.values.push_back(std::pow(10.0, e));
    return t;
  }
  if (fits125) return t125;
  return linear_ticks(lo, hi, max_ticks);
}

std::string tick_label(double value, const Ticks& ticks) {
  if (!std::isfinite(value)) return value > 0 ? "inf" : value < 0 ? "-inf" : "nan";
  if (ticks.log) {
    // Log ticks are far apart: each is written to its own precision, all in one style.
    if (value <= 0) return "0";
    bool scientific = false;
    for (double v : ticks.values) scientific |= v > 0 && (exponent10(v) < -3 || exponent10(v) >= 5);
    const int e = exponent10(value);
    return format(value, -e, scientific || e < -3 || e >= 5, e);
  }
  if (value == 0 || std::fabs(value) < ticks.step * 1e-6) return "0";
  // One style per axis, from its largest value, so that the labels line up.
  double magnitude = ticks.step;
  for (double v : ticks.values) magnitude = std::max(magnitude, std::fabs(v));
  const int step_exp = exponent10(ticks.step);
  return format(value, -step_exp, magnitude >= 1e5 || magnitude < 1e-3, step_exp);
}

}  // namespace ptn::out
