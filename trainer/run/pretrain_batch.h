// Batches for encoder pre-training (nn::PretrainStep): objects, each seen from a start view
// and turned K times by one action in one direction per sequence (as the original code
// draws them), the targets being the dataset's stored views along the way.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "nn/camera.h"
#include "nn/pretrain_step.h"
#include "trainer/data/dataset/reader.h"
#include "trainer/data/rng.h"

namespace ptn::run {

// Every sequence of K turns the allowed views admit. One turn goes to the next allowed view
// in azimuth, up or down; where the allowed views lie evenly around the whole circle (all
// 24, or the 8 of "sparse"), a sequence wraps around, else (the 8 of "narrow") it must stay
// within them.
class ViewWalks {
 public:
  struct Walk {
    std::vector<std::uint32_t> views;  // stored view indices: the start, then one per turn
    int direction;                     // +1: up in azimuth (action +15 degrees), -1: down
  };
  // `allowed`: indices into `stored`. Throws std::invalid_argument when no sequence of
  // `turns` turns exists.
  ViewWalks(std::span<const nn::View> stored, std::vector<std::uint32_t> allowed, std::uint32_t turns);
  const std::vector<Walk>& walks() const { return walks_; }
  std::uint32_t turns() const { return turns_; }

 private:
  std::vector<Walk> walks_;
  std::uint32_t turns_;
};

struct PretrainSample {
  std::uint32_t record = 0, walk = 0;
};

// `batch` samples, drawn in order from `rng`: a record, then a walk, each uniformly.
std::vector<PretrainSample> draw_pretrain_batch(data::Rng& rng, std::uint32_t records, const ViewWalks& walks,
                                                std::uint32_t batch);

struct PretrainHostBatch {
  std::vector<float> images, actions, target_images, target_masks;
  nn::PretrainBatch view() const { return {images, actions, target_images, target_masks}; }
};

// The batch in nn::PretrainBatch's layouts: images in [-1, 1] (x * 2 - 1, as PTN's input),
// one-hot actions, and masks at 64 x 64: stored masks of 32 x 32 upsampled by 2 (nearest),
// of 64 x 64 as they are; other sizes throw std::invalid_argument.
PretrainHostBatch fill_pretrain_batch(const data::Dataset& d, const ViewWalks& walks,
                                      std::span<const PretrainSample> samples);

}  // namespace ptn::run
