#include "trainer/infer/baselines.h"

#include <algorithm>

#include "trainer/infer/error.h"
#include "trainer/infer/predictor.h"

namespace ptn::infer {

std::vector<float> mean_shape(const data::Dataset& train) {
  if (train.size() == 0) throw InferError(train.path().string() + ": no objects for the mean shape");
  const std::size_t n =
      std::size_t{train.info().voxel_resolution} * train.info().voxel_resolution * train.info().voxel_resolution;
  std::vector<std::uint32_t> counts(n, 0);
  std::vector<std::uint8_t> v(n);
  for (std::size_t r = 0; r < train.size(); ++r) {
    data::unpack_volume(train.record(r), std::span<std::uint8_t>(v));
    for (std::size_t i = 0; i < n; ++i) counts[i] += v[i];
  }
  std::vector<float> mean(n);
  for (std::size_t i = 0; i < n; ++i)
    mean[i] = static_cast<float>(static_cast<double>(counts[i]) / static_cast<double>(train.size()));
  return mean;
}

std::vector<run::Sample> training_subsample(const data::Dataset& train, std::size_t max_pairs,
                                            std::span<const std::uint32_t> views) {
  const std::size_t total = train.size() * views.size();
  const std::size_t n = std::min(total, max_pairs);
  std::vector<run::Sample> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    // Pair floor(i * total / n): strictly increasing, first pair 0, spread evenly
    // (i * total stays far below 2^64 for any subsample size in use).
    const std::size_t p = static_cast<std::size_t>(std::uint64_t{i} * total / n);
    out.push_back({static_cast<std::uint32_t>(p / views.size()), views[p % views.size()]});
  }
  return out;
}

std::vector<float> sample_images(const data::Dataset& d, std::span<const run::Sample> samples) {
  std::vector<float> out(samples.size() * kImageFloats);
  run::fill_images(d, samples, out);
  return out;
}

data::Image stored_image(const data::Dataset& d, const run::Sample& sample) {
  const data::RecordView r = d.record(sample.record);
  data::Image image(r.image_width, r.image_height, r.image_channels);
  const std::span<const std::uint8_t> bytes = r.image(sample.view);
  std::copy(bytes.begin(), bytes.end(), image.pixels.begin());
  return image;
}

std::vector<float> sample_volumes(const data::Dataset& d, std::span<const run::Sample> samples) {
  std::vector<float> out(samples.size() * kVolumeFloats);
  run::fill_volumes(d, samples, out);
  return out;
}

}  // namespace ptn::infer
