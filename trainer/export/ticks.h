// Axis ticks for plots: "nice" values (1, 2 or 5 times a power of ten) and their labels.
#pragma once

#include <string>
#include <vector>

namespace ptn::out {

// Ticks of one axis: where they go and how fine they are (for the labels' precision).
struct Ticks {
  std::vector<double> values;  // increasing, within the range asked for
  double step = 1;             // linear spacing; for log ticks, the ratio between them
  bool log = false;
};

// The smallest step of the form {1, 2, 5} x 10^k that puts at most max_ticks (>= 2)
// multiples of itself in [lo, hi] (lo < hi, finite).
double nice_step(double lo, double hi, int max_ticks);

// The multiples of step (> 0) in [lo, hi] (within rounding), at most 10000 of them.
Ticks ticks_at(double lo, double hi, double step);

// The multiples of nice_step(lo, hi, max_ticks) in [lo, hi] (within rounding).
Ticks linear_ticks(double lo, double hi, int max_ticks);

// Ticks for a log axis over [lo, hi] (0 < lo < hi): the 1-2-5 values in range where fewer
// than three powers of ten fall inside and at most max_ticks of them do; else every m-th
// power of ten (m from 1, 2, 5, 10, ...) if at least two fit; else linear_ticks.
Ticks log_ticks(double lo, double hi, int max_ticks);

// A tick's label, with as many decimals as `ticks` needs to tell its values apart: "0.25",
// "150", "-2", "1.5e6" and "5e-4" (exponent form below 1e-3 and from 1e5 on, for the whole
// axis if any of its ticks needs it), never "-0". Log ticks each get their own decade's digits.
std::string tick_label(double value, const Ticks& ticks);

}  // namespace ptn::out
