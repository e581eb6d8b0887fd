// Nearest neighbours in L2 over fixed-length feature vectors (pixels or identity codes),
// by brute force as one matrix product per batch of queries.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace ptn::infer {

class NearestIndex {
 public:
  // `features` holds rows of `dim` values, one per candidate (dim > 0, at least one row).
  NearestIndex(std::vector<float> features, std::size_t dim);

  std::size_t size() const { return rows_; }
  std::size_t dim() const { return dim_; }
  // For each query row (queries.size() a multiple of dim), the candidate nearest in L2;
  // the lowest index on ties, so the answer is deterministic.
  std::vector<std::size_t> nearest(std::span<const float> queries) const;

 private:
  std::vector<float> features_;
  std::vector<double> norms_;  // squared L2 norm of each candidate
  std::size_t dim_, rows_;
};

}  // namespace ptn::infer
