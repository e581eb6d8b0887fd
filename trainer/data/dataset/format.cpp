#include "trainer/data/dataset/format.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>

#include "trainer/data/dataset/bytes.h"
#include "trainer/data/dataset/crc32c.h"
#include "trainer/data/error.h"

namespace ptn::data {
namespace {

[[noreturn]] void fail(const std::string& what, const std::string& cause) { throw DataError(what + ": " + cause); }

void check_side(const std::string& what, const char* field, std::uint32_t v, std::uint32_t max) {
  if (v == 0 || v > max)
    fail(what, std::string(field) + " " + std::to_string(v) + " outside 1.." + std::to_string(max));
}

bool positive_finite(double v) { return std::isfinite(v) && v > 0; }

}  // namespace

bool operator==(const DatasetInfo& a, const DatasetInfo& b) {
  auto same_view = [](const nn::View& x, const nn::View& y) {
    return x.azimuth == y.azimuth && x.elevation == y.elevation;
  };
  return a.image_width == b.image_width && a.image_height == b.image_height && a.image_channels == b.image_channels &&
         a.mask_width == b.mask_width && a.mask_height == b.mask_height && a.voxel_resolution == b.voxel_resolution &&
         std::equal(a.views.begin(), a.views.end(), b.views.begin(), b.views.end(), same_view) &&
         a.camera.focal == b.camera.focal && a.camera.distance == b.camera.distance && a.camera.near == b.camera.near &&
         a.camera.far == b.camera.far && a.categories == b.categories;
}

void validate_info(const DatasetInfo& info, const std::string& what) {
  check_side(what, "image width", info.image_width, kMaxImageSide);
  check_side(what, "image height", info.image_height, kMaxImageSide);
  if (info.image_channels != 1 && info.image_channels != 3 && info.image_channels != 4)
    fail(what, "image channels " + std::to_string(info.image_channels) + " not 1, 3 or 4");
  check_side(what, "mask width", info.mask_width, kMaxImageSide);
  check_side(what, "mask height", info.mask_height, kMaxImageSide);
  check_side(what, "voxel resolution", info.voxel_resolution, kMaxVoxelResolution);
  if (info.views.empty() || info.views.size() > kMaxViews)
    fail(what, "view count " + std::to_string(info.views.size()) + " outside 1.." + std::to_string(kMaxViews));
  for (std::size_t k = 0; k < info.views.size(); ++k)
    if (!std::isfinite(info.views[k].azimuth) || !std::isfinite(info.views[k].elevation))
      fail(what, "view " + std::to_string(k) + " has a non-finite angle");
  const auto& c = info.camera;
  if (!positive_finite(c.focal) || !positive_finite(c.distance) || !positive_finite(c.near) ||
      !positive_finite(c.far) || !(c.near < c.far))
    fail(what, "camera needs finite focal, distance > 0 and 0 < near < far");
  if (info.categories.size() > kMaxCategories)
    fail(what, "more than " + std::to_string(kMaxCategories) + " categories");
  std::set<std::string> seen;
  for (const auto& name : info.categories) {
    if (name.empty() || name.size() > kMaxCategoryBytes)
      fail(what,
           "category name length " + std::to_string(name.size()) + " outside 1.." + std::to_string(kMaxCategoryBytes));
    if (!seen.insert(name).second) fail(what, "category '" + name + "' listed twice");
  }
}

RecordLayout record_layout(const DatasetInfo& info, std::uint32_t model_id_bytes, std::uint32_t source_bytes) {
  RecordLayout l;
  const std::uint64_t k = info.views.size();
  const std::uint64_t n = info.voxel_resolution;
  l.image_bytes = std::uint64_t{info.image_width} * info.image_height * info.image_channels;
  l.mask_bytes = std::uint64_t{info.mask_width} * info.mask_height;
  l.voxel_bytes = (n * n * n + 7) / 8;
  l.images_offset = kRecordFixedBytes + pad8(std::uint64_t{model_id_bytes} + source_bytes);
  l.masks_offset = l.images_offset + pad8(k * l.image_bytes);
  l.voxels_offset = l.masks_offset + pad8(k * l.mask_bytes);
  l.size = l.voxels_offset + pad8(l.voxel_bytes);
  return l;
}

std::uint64_t header_bytes(const DatasetInfo& info) {
  std::uint64_t n = kFixedHeaderBytes + kViewEntryBytes * info.views.size();
  for (const auto& name : info.categories) n += 4 + name.size();
  return pad8(n);
}

std::vector<std::uint8_t> encode_header(const DatasetInfo& info, const HeaderCounts& counts) {
  // Stored at the offsets of the table in docs/dataset.md; zero-filled padding.
  std::vector<std::uint8_t> h(header_bytes(info), 0);
  std::uint8_t* p = h.data();
  std::copy(kDatasetMagic.begin(), kDatasetMagic.end(), p);
  le::store_u32(p + 8, kFormatVersion);
  le::store_u32(p + 12, static_cast<std::uint32_t>(h.size()));
  le::store_u64(p + 16, counts.record_count);
  le::store_u64(p + 24, counts.index_offset);
  le::store_u64(p + 32, counts.file_size);
  le::store_u32(p + 40, info.image_width);
  le::store_u32(p + 44, info.image_height);
  le::store_u32(p + 48, info.image_channels);
  le::store_u32(p + 52, info.mask_width);
  le::store_u32(p + 56, info.mask_height);
  le::store_u32(p + 60, info.voxel_resolution);
  le::store_u32(p + 64, info.view_count());
  le::store_u32(p + 68, static_cast<std::uint32_t>(info.categories.size()));
  le::store_f64(p + 72, info.camera.focal);
  le::store_f64(p + 80, info.camera.distance);
  le::store_f64(p + 88, info.camera.near);
  le::store_f64(p + 96, info.camera.far);
  // 104: reserved, 108: checksum (filled in by the writer), both zero here.
  std::size_t at = kFixedHeaderBytes;
  for (const auto& view : info.views) {
    le::store_f64(p + at, view.azimuth);
    le::store_f64(p + at + 8, view.elevation);
    at += kViewEntryBytes;
  }
  for (const auto& name : info.categories) {
    le::store_u32(p + at, static_cast<std::uint32_t>(name.size()));
    std::copy(name.begin(), name.end(), p + at + 4);
    at += 4 + name.size();
  }
  return h;
}

DecodedHeader decode_header(std::span<const std::uint8_t> file, const std::string& name) {
  const std::uint64_t size = file.size();
  if (size == 0) fail(name, "empty file, not a PTN dataset");
  const std::size_t compared = std::min<std::size_t>(size, kDatasetMagic.size());
  if (!std::equal(kDatasetMagic.begin(), kDatasetMagic.begin() + compared, file.begin()))
    fail(name, "not a PTN dataset (bad magic)");
  if (size < 12) fail(name, "truncated: " + std::to_string(size) + " bytes, too short for a header");
  const std::uint8_t* p = file.data();
  const std::uint32_t version = le::load_u32(p + 8);
  if (version > kFormatVersion)
    fail(name, "written by a newer ptn-data: version " + std::to_string(version) + ", this reads " +
                   std::to_string(kFormatVersion));
  if (version == 0) fail(name, "invalid format version 0");
  if (size < kFixedHeaderBytes) fail(name, "truncated: " + std::to_string(size) + " bytes, too short for a header");

  DecodedHeader d;
  d.header_bytes = le::load_u32(p + 12);
  d.counts.record_count = le::load_u64(p + 16);
  d.counts.index_offset = le::load_u64(p + 24);
  d.counts.file_size = le::load_u64(p + 32);
  if (d.counts.file_size != size)
    fail(name, (d.counts.file_size > size ? "truncated: header says " : "corrupt: header says ") +
                   std::to_string(d.counts.file_size) + " bytes, the file has " + std::to_string(size));
  if (d.header_bytes < kFixedHeaderBytes || d.header_bytes % 8 != 0 || d.header_bytes > size)
    fail(name, "corrupt header: header size " + std::to_string(d.header_bytes));
  const std::uint64_t index_offset = d.counts.index_offset;
  if (index_offset % 8 != 0 || index_offset < d.header_bytes || index_offset > size ||
      (size - index_offset) % kIndexEntryBytes != 0 ||
      (size - index_offset) / kIndexEntryBytes != d.counts.record_count)
    fail(name, "corrupt header: index at " + std::to_string(index_offset) + " for " +
                   std::to_string(d.counts.record_count) + " records does not end the file");
  d.checksum = le::load_u32(p + kHeaderChecksumOffset);
  const std::uint32_t actual = header_checksum(file.first(d.header_bytes), file.subspan(index_offset));
  if (actual != d.checksum) fail(name, "header or index checksum mismatch (corrupt file)");

  DatasetInfo& info = d.info;
  info.image_width = le::load_u32(p + 40);
  info.image_height = le::load_u32(p + 44);
  info.image_channels = le::load_u32(p + 48);
  info.mask_width = le::load_u32(p + 52);
  info.mask_height = le::load_u32(p + 56);
  info.voxel_resolution = le::load_u32(p + 60);
  const std::uint32_t view_count = le::load_u32(p + 64);
  const std::uint32_t category_count = le::load_u32(p + 68);
  info.camera.focal = le::load_f64(p + 72);
  info.camera.distance = le::load_f64(p + 80);
  info.camera.near = le::load_f64(p + 88);
  info.camera.far = le::load_f64(p + 96);
  if (le::load_u32(p + 104) != 0) fail(name, "corrupt header: reserved field is not zero");

  // Tables: bounded by the header size, which lies inside the file.
  if (view_count == 0 || view_count > kMaxViews) fail(name, "corrupt header: view count " + std::to_string(view_count));
  if (category_count > kMaxCategories) fail(name, "corrupt header: category count " + std::to_string(category_count));
  std::uint64_t at = kFixedHeaderBytes;
  if (at + std::uint64_t{view_count} * kViewEntryBytes > d.header_bytes)
    fail(name, "corrupt header: view table overruns the header");
  info.views.resize(view_count);
  for (auto& view : info.views) {
    view.azimuth = le::load_f64(p + at);
    view.elevation = le::load_f64(p + at + 8);
    at += kViewEntryBytes;
  }
  info.categories.clear();
  info.categories.reserve(category_count);
  for (std::uint32_t c = 0; c < category_count; ++c) {
    if (at + 4 > d.header_bytes) fail(name, "corrupt header: category table overruns the header");
    const std::uint32_t len = le::load_u32(p + at);
    at += 4;
    if (len > kMaxCategoryBytes || at + len > d.header_bytes)
      fail(name, "corrupt header: category " + std::to_string(c) + " name length " + std::to_string(len));
    info.categories.emplace_back(reinterpret_cast<const char*>(p + at), len);
    at += len;
  }
  if (pad8(at) != d.header_bytes)
    fail(name,
         "corrupt header: tables end at " + std::to_string(at) + ", header size " + std::to_string(d.header_bytes));
  validate_info(info, name + ": corrupt header");
  return d;
}

std::uint32_t header_checksum(std::span<const std::uint8_t> header, std::span<const std::uint8_t> index) {
  static constexpr std::array<std::uint8_t, 4> kZero{};
  std::uint32_t crc = crc32c(header.first(kHeaderChecksumOffset));
  crc = crc32c(kZero, crc);
  crc = crc32c(header.subspan(kHeaderChecksumOffset + 4), crc);
  return crc32c(index, crc);
}

void encode_index_entry(std::uint8_t* out, const IndexEntry& e) {
  le::store_u64(out, e.offset);
  le::store_u64(out + 8, e.size);
  le::store_u32(out + 16, e.category);
  le::store_u32(out + 20, e.checksum);
  le::store_u32(out + 24, e.model_id_bytes);
  le::store_u32(out + 28, e.source_bytes);
}

IndexEntry decode_index_entry(const std::uint8_t* in) {
  IndexEntry e;
  e.offset = le::load_u64(in);
  e.size = le::load_u64(in + 8);
  e.category = le::load_u32(in + 16);
  e.checksum = le::load_u32(in + 20);
  e.model_id_bytes = le::load_u32(in + 24);
  e.source_bytes = le::load_u32(in + 28);
  return e;
}

}  // namespace ptn::data
