// Batches from a dataset, in the layouts the model takes: no decoding, just copies and
// scaling out of the memory-mapped records.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "trainer/data/dataset/reader.h"
#include "trainer/data/rng.h"

namespace ptn::run {

// One object of a batch and the view it is seen from as input.
struct Sample {
  std::uint32_t record = 0;
  std::uint32_t view = 0;
};

// `batch` objects drawn uniformly from `records`, each with an input view drawn from
// `input_views`: the views a partial-view run (--views) may see, as inputs as well as
// targets (the paper limits both in fine-tuning); evaluation takes every view.
std::vector<Sample> draw_samples(data::Rng& rng, std::uint32_t records, std::span<const std::uint32_t> input_views,
                                 std::uint32_t batch);

// Input images [B, 3, 64, 64], scaled to [-1, 1] (x * 2 - 1, as the original).
void fill_images(const data::Dataset& d, std::span<const Sample> batch, std::span<float> out);
// Masks [B, V, H, W] in [0, 1]: every stored view of each object.
void fill_masks(const data::Dataset& d, std::span<const Sample> batch, std::span<float> out);
// Volumes [B, 1, N, N, N], 0 or 1.
void fill_volumes(const data::Dataset& d, std::span<const Sample> batch, std::span<float> out);

// The dataset must have what the model expects: 64x64 RGB images, masks at mask_size,
// 32^3 voxels, and every record intact (its CRC-32C); throws naming the first difference.
void check_dataset(const data::Dataset& d, std::uint32_t mask_size);

}  // namespace ptn::run
