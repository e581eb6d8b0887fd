// The paper's baselines, from the training split: the mean shape, and the nearest
// neighbour's volume, searched over a bounded subsample of (object, view) inputs.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "trainer/data/dataset/reader.h"
#include "trainer/data/image.h"
#include "trainer/run/batch.h"

namespace ptn::infer {

// The voxel-wise mean of every volume of `train` (N^3 values in [0, 1]); thresholded at
// 0.5 by the IoU, it is the mean-shape prediction for any input.
std::vector<float> mean_shape(const data::Dataset& train);

// At most max_pairs (object, view) pairs of `train` among the given views (not empty, each
// below the view count), evenly spaced over all of them in (record, view) order, so that every
// object and every view is represented; all pairs when they are no more. Deterministic.
std::vector<run::Sample> training_subsample(const data::Dataset& train, std::size_t max_pairs,
                                            std::span<const std::uint32_t> views);

// Input images [n, 3, 64, 64] in [-1, 1] of the samples (the model's input, and the
// pixel features of the nearest-neighbour baseline).
std::vector<float> sample_images(const data::Dataset& d, std::span<const run::Sample> samples);

// The stored RGB image of a sample, as rendered (for pictures).
data::Image stored_image(const data::Dataset& d, const run::Sample& sample);

// Ground-truth volumes [n, 32^3] of the samples' objects, 0 or 1.
std::vector<float> sample_volumes(const data::Dataset& d, std::span<const run::Sample> samples);

}  // namespace ptn::infer
