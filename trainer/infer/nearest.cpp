#include "trainer/infer/nearest.h"

#include <Eigen/Core>
#include <string>

#include "trainer/infer/error.h"

namespace ptn::infer {
namespace {
using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
}  // namespace

NearestIndex::NearestIndex(std::vector<float> features, std::size_t dim)
    : features_(std::move(features)), dim_(dim), rows_(dim == 0 ? 0 : features_.size() / dim) {
  if (dim == 0 || rows_ == 0 || features_.size() % dim != 0)
    throw InferError("nearest neighbours: " + std::to_string(features_.size()) + " values are not rows of " +
                     std::to_string(dim));
  norms_.resize(rows_);
  for (std::size_t r = 0; r < rows_; ++r) {
    double s = 0;
    for (std::size_t k = 0; k < dim_; ++k) s += double{features_[r * dim_ + k]} * features_[r * dim_ + k];
    norms_[r] = s;
  }
}

std::vector<std::size_t> NearestIndex::nearest(std::span<const float> queries) const {
  if (queries.size() % dim_ != 0)
    throw InferError("nearest neighbours: queries of " + std::to_string(queries.size()) + " values are not rows of " +
                     std::to_string(dim_));
  const std::size_t m = queries.size() / dim_;
  std::vector<std::size_t> out(m, 0);
  if (m == 0) return out;
  const Eigen::Map<const RowMatrix> q(queries.data(), static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(dim_));
  const Eigen::Map<const RowMatrix> t(features_.data(), static_cast<Eigen::Index>(rows_),
                                      static_cast<Eigen::Index>(dim_));
  // |q - t|^2 = |q|^2 - 2 q.t + |t|^2; |q|^2 is the same for every candidate of a query.
  const RowMatrix dots = q * t.transpose();
  for (std::size_t i = 0; i < m; ++i) {
    double best = 0;
    for (std::size_t r = 0; r < rows_; ++r) {
      const double d = norms_[r] - 2.0 * double{dots(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(r))};
      if (r == 0 || d < best) {
        best = d;
        out[i] = r;
      }
    }
  }
  return out;
}

}  // namespace ptn::infer
