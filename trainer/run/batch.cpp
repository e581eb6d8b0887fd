#include "trainer/run/batch.h"

#include <stdexcept>

#include "nn/ptn_model.h"

namespace ptn::run {

std::vector<Sample> draw_samples(data::Rng& rng, std::uint32_t records, std::span<const std::uint32_t> input_views,
                                 std::uint32_t batch) {
  if (records == 0 || input_views.empty())
    throw std::invalid_argument("draw_samples: no objects or no views to draw from");
  std::vector<Sample> out;
  for (std::uint32_t i = 0; i < batch; ++i) {
    const std::uint32_t record = rng.below(records);
    out.push_back({record, input_views[rng.below(static_cast<std::uint32_t>(input_views.size()))]});
  }
  return out;
}

void fill_images(const data::Dataset& d, std::span<const Sample> batch, std::span<float> out) {
  const std::size_t per = 3 * nn::kImageSize * nn::kImageSize;
  for (std::size_t b = 0; b < batch.size(); ++b) {
    const std::span<float> image = out.subspan(b * per, per);
    data::unpack_image(d.record(batch[b].record), batch[b].view, image);
    for (float& x : image) x = x * 2.0f - 1.0f;
  }
}

void fill_masks(const data::Dataset& d, std::span<const Sample> batch, std::span<float> out) {
  const data::DatasetInfo& info = d.info();
  const std::size_t per = std::size_t{info.mask_width} * info.mask_height;
  for (std::size_t b = 0; b < batch.size(); ++b) {
    const data::RecordView r = d.record(batch[b].record);
    for (std::uint32_t k = 0; k < info.view_count(); ++k)
      data::unpack_mask(r, k, out.subspan((b * info.view_count() + k) * per, per));
  }
}

void fill_volumes(const data::Dataset& d, std::span<const Sample> batch, std::span<float> out) {
  const std::size_t per = std::size_t{nn::kVoxels} * nn::kVoxels * nn::kVoxels;
  for (std::size_t b = 0; b < batch.size(); ++b)
    data::unpack_volume(d.record(batch[b].record), out.subspan(b * per, per));
}

void check_dataset(const data::Dataset& d, std::uint32_t mask_size) {
  data::ExpectedLayout want;
  want.image_size = nn::kImageSize;
  want.image_channels = 3;
  want.mask_size = mask_size;
  want.voxel_resolution = nn::kVoxels;
  want.view_count = d.info().view_count();  // any view set; the trainer takes the file's
  want.camera = d.info().camera;
  d.check_compatible(want);
  d.verify();  // a flipped bit must stop the run, not train it on a corrupt record
}

}  // namespace ptn::run
