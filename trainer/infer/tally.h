// IoU sums of an evaluation: per method (the model and each baseline), overall, per input
// view and per category, summed in input order in double, so the means are deterministic.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ptn::infer {

// One predictor of volumes being evaluated.
struct Method {
  std::string name;         // column name: "model", "mean_shape", "nn", ...
  std::string description;  // what it is, for the report
};

class IouTally {
 public:
  // Empty sums for `methods` over `views` input views and the dataset's categories.
  IouTally(std::vector<Method> methods, std::uint32_t views, std::vector<std::string> categories);

  // Adds one instance's IoU for method m, seen from `view`, of `category` (indices; InferError if out of range).
  void add(std::size_t m, std::uint32_t view, std::uint32_t category, double iou);

  const std::vector<Method>& methods() const { return methods_; }
  const std::vector<std::string>& categories() const { return categories_; }
  std::uint32_t views() const { return views_; }
  // Instances added for method m: overall, of a view, of a category.
  std::uint64_t count(std::size_t m) const { return all_[m].n; }
  std::uint64_t view_count(std::size_t m, std::uint32_t v) const { return by_view_[m][v].n; }
  std::uint64_t category_count(std::size_t m, std::uint32_t c) const { return by_category_[m][c].n; }
  // Mean IoU of method m, overall, of a view, of a category; NaN where nothing was added.
  double mean(std::size_t m) const { return all_[m].mean(); }
  double view_mean(std::size_t m, std::uint32_t v) const { return by_view_[m][v].mean(); }
  double category_mean(std::size_t m, std::uint32_t c) const { return by_category_[m][c].mean(); }

 private:
  struct Sum {
    double sum = 0;
    std::uint64_t n = 0;
    double mean() const;
  };
  std::vector<Method> methods_;
  std::uint32_t views_;
  std::vector<std::string> categories_;
  std::vector<Sum> all_;
  std::vector<std::vector<Sum>> by_view_, by_category_;
};

}  // namespace ptn::infer
