#include "trainer/infer/tally.h"

#include <limits>

#include "trainer/infer/error.h"

namespace ptn::infer {

double IouTally::Sum::mean() const {
  return n == 0 ? std::numeric_limits<double>::quiet_NaN() : sum / static_cast<double>(n);
}

IouTally::IouTally(std::vector<Method> methods, std::uint32_t views, std::vector<std::string> categories)
    : methods_(std::move(methods)),
      views_(views),
      categories_(std::move(categories)),
      all_(methods_.size()),
      by_view_(methods_.size(), std::vector<Sum>(views)),
      by_category_(methods_.size(), std::vector<Sum>(categories_.size())) {}

void IouTally::add(std::size_t m, std::uint32_t view, std::uint32_t category, double iou) {
  if (m >= methods_.size() || view >= views_ || category >= categories_.size())
    throw InferError("IoU tally: method " + std::to_string(m) + ", view " + std::to_string(view) + " or category " +
                     std::to_string(category) + " out of range");
  for (Sum* s : {&all_[m], &by_view_[m][view], &by_category_[m][category]}) {
    s->sum += iou;
    ++s->n;
  }
}

}  // namespace ptn::infer
