// Reads one split of a PTN dataset (docs/dataset.md) through a read-only memory
// mapping. open() validates header, index and checksum; records are views into the
// mapping (no copies, no decoding); the unpack helpers turn them into bytes or floats.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "trainer/data/dataset/format.h"
#include "trainer/data/volume.h"

namespace ptn::data {

// One record, pointing into the mapping; valid while its Dataset lives.
struct RecordView {
  std::uint32_t category = 0;  // index into DatasetInfo::categories
  std::string_view category_name;
  std::string_view model_id;
  std::string_view source;
  std::span<const std::uint8_t> images;  // [K, H, W, C] uint8
  std::span<const std::uint8_t> masks;   // [K, Hm, Wm] uint8 coverage
  std::span<const std::uint8_t> voxels;  // N^3 bits, bit i = voxel i, least significant first
  std::uint32_t view_count = 0, voxel_resolution = 0;
  std::uint32_t image_width = 0, image_height = 0, image_channels = 0, mask_width = 0, mask_height = 0;
  std::size_t image_bytes = 0, mask_bytes = 0;  // per view

  // View k's image, [H, W, C]; k < view_count.
  std::span<const std::uint8_t> image(std::uint32_t k) const { return images.subspan(k * image_bytes, image_bytes); }
  // View k's mask, [Hm, Wm]; k < view_count.
  std::span<const std::uint8_t> mask(std::uint32_t k) const { return masks.subspan(k * mask_bytes, mask_bytes); }
};

// What the trainer needs a dataset to match (check_compatible).
struct ExpectedLayout {
  std::uint32_t image_size = 64;  // square images
  std::uint32_t image_channels = 3;
  std::uint32_t mask_size = 32;  // square masks, the projector's resolution
  std::uint32_t voxel_resolution = 32;
  std::uint32_t view_count = 24;
  nn::Camera camera = nn::camera_preset();
  std::vector<nn::View> views;  // when not empty, the view angles must match too
  double tolerance = 1e-9;      // relative, for camera values and angles
};

class Dataset {
 public:
  // Maps `path` read-only and validates magic, version, sizes, checksum and index.
  static Dataset open(const std::filesystem::path& path);

  Dataset(Dataset&& other) noexcept;
  Dataset& operator=(Dataset&& other) noexcept;
  Dataset(const Dataset&) = delete;
  Dataset& operator=(const Dataset&) = delete;
  ~Dataset();

  const DatasetInfo& info() const { return info_; }
  // Number of records.
  std::size_t size() const { return index_.size(); }
  const std::filesystem::path& path() const { return path_; }

  // Record i as spans into the mapping; throws DataError if it disagrees with the index.
  RecordView record(std::size_t i) const;
  // Throws DataError unless record i's bytes match the CRC-32C in the index.
  void verify_record(std::size_t i) const;
  // verify_record for every record.
  void verify() const;
  // Throws DataError naming the first field that differs from `expected`.
  void check_compatible(const ExpectedLayout& expected) const;

 private:
  Dataset() = default;
  void close() noexcept;

  std::filesystem::path path_;
  const std::uint8_t* data_ = nullptr;
  std::size_t bytes_ = 0;
  DatasetInfo info_;
  std::vector<IndexEntry> index_;
};

// The record's volume as 0/1 bytes, [D, H, W].
Volume unpack_volume(const RecordView& record);
// Into `out` (N^3 bytes), 0 or 1.
void unpack_volume(const RecordView& record, std::span<std::uint8_t> out);
// Into `out` (N^3 floats), 0.0 or 1.0.
void unpack_volume(const RecordView& record, std::span<float> out);
// View k's mask into `out` (Hm * Wm floats), coverage / 255 in [0, 1].
void unpack_mask(const RecordView& record, std::uint32_t k, std::span<float> out);
// View k's image into `out` (C * H * W floats), planar [C, H, W] (NCHW), value / 255 in [0, 1].
void unpack_image(const RecordView& record, std::uint32_t k, std::span<float> out);

}  // namespace ptn::data
