#include "trainer/run/pretrain_batch.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "nn/ptn_model.h"
#include "nn/rotator_model.h"

namespace ptn::run {
namespace {

// Whether views at these ascending azimuths lie evenly around the whole circle.
bool evenly_around(const std::vector<double>& az) {
  if (az.size() < 2) return false;
  const double step = 360.0 / double(az.size());
  for (std::size_t i = 0; i < az.size(); ++i) {
    const double next = i + 1 < az.size() ? az[i + 1] : az[0] + 360.0;
    if (std::abs(next - az[i] - step) > 1e-6) return false;
  }
  return true;
}

}  // namespace

ViewWalks::ViewWalks(std::span<const nn::View> stored, std::vector<std::uint32_t> allowed, std::uint32_t turns)
    : turns_(turns) {
  for (std::uint32_t k : allowed)
    if (k >= stored.size()) throw std::invalid_argument("view " + std::to_string(k) + " is not a stored view");
  std::sort(allowed.begin(), allowed.end(),
            [&](std::uint32_t a, std::uint32_t b) { return stored[a].azimuth < stored[b].azimuth; });
  allowed.erase(std::unique(allowed.begin(), allowed.end()), allowed.end());
  std::vector<double> az;
  for (std::uint32_t k : allowed) az.push_back(stored[k].azimuth);
  const bool ring = evenly_around(az);
  const auto n = static_cast<std::int64_t>(allowed.size());
  for (std::int64_t start = 0; start < n; ++start)
    for (const int direction : {+1, -1}) {
      Walk w{{}, direction};
      for (std::int64_t j = 0; j <= turns; ++j) {
        std::int64_t at = start + direction * j;
        if (ring) at = ((at % n) + n) % n;
        if (at < 0 || at >= n) break;
        w.views.push_back(allowed[static_cast<std::size_t>(at)]);
      }
      if (w.views.size() == turns + 1) walks_.push_back(std::move(w));
    }
  if (walks_.empty())
    throw std::invalid_argument("pre-training with " + std::to_string(turns) + " turns needs " +
                                std::to_string(turns + 1) + " views in a row; the " + std::to_string(n) +
                                " views allowed give at most " + std::to_string(std::max<std::int64_t>(n - 1, 0)));
}

std::vector<PretrainSample> draw_pretrain_batch(data::Rng& rng, std::uint32_t records, const ViewWalks& walks,
                                                std::uint32_t batch) {
  std::vector<PretrainSample> out;
  const auto count = static_cast<std::uint32_t>(walks.walks().size());
  for (std::uint32_t b = 0; b < batch; ++b) {
    const std::uint32_t record = rng.below(records);
    out.push_back({record, rng.below(count)});
  }
  return out;
}

PretrainHostBatch fill_pretrain_batch(const data::Dataset& d, const ViewWalks& walks,
                                      std::span<const PretrainSample> samples) {
  const data::DatasetInfo& info = d.info();
  const std::uint32_t S = nn::kImageSize, mw = info.mask_width;
  if (info.mask_height != mw || (mw != S && 2 * mw != S))
    throw std::invalid_argument("pre-training takes masks of 32 x 32 or 64 x 64; the dataset's are " +
                                std::to_string(mw) + " x " + std::to_string(info.mask_height));
  const std::size_t B = samples.size(), K = walks.turns(), image = 3 * S * S, plane = std::size_t{S} * S;
  PretrainHostBatch out;
  out.images.resize(B * image);
  out.actions.assign(K * B * nn::kActions, 0.0f);
  out.target_images.resize(K * B * image);
  out.target_masks.resize(K * B * plane);
  std::vector<float> mask(std::size_t{mw} * mw);
  auto scaled_image = [&](const data::RecordView& r, std::uint32_t view, std::span<float> into) {
    data::unpack_image(r, view, into);
    for (float& x : into) x = x * 2.0f - 1.0f;
  };
  for (std::size_t b = 0; b < B; ++b) {
    const ViewWalks::Walk& w = walks.walks().at(samples[b].walk);
    const data::RecordView r = d.record(samples[b].record);
    scaled_image(r, w.views[0], std::span(out.images).subspan(b * image, image));
    for (std::size_t k = 0; k < K; ++k) {
      const std::size_t at = k * B + b;
      out.actions[at * nn::kActions + (w.direction > 0 ? 2 : 0)] = 1.0f;
      scaled_image(r, w.views[k + 1], std::span(out.target_images).subspan(at * image, image));
      data::unpack_mask(r, w.views[k + 1], mask);
      const std::uint32_t f = S / mw;  // 1 or 2
      for (std::uint32_t y = 0; y < S; ++y)
        for (std::uint32_t x = 0; x < S; ++x) out.target_masks[at * plane + y * S + x] = mask[(y / f) * mw + x / f];
    }
  }
  return out;
}

}  // namespace ptn::run
