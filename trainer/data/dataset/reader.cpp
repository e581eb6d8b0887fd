#include "trainer/data/dataset/reader.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <utility>

#include "trainer/data/dataset/bytes.h"
#include "trainer/data/dataset/crc32c.h"
#include "trainer/data/error.h"

namespace ptn::data {
namespace {

bool close_enough(double a, double b, double tolerance) {
  return std::abs(a - b) <= tolerance * std::max({1.0, std::abs(a), std::abs(b)});
}

std::string size_text(std::uint32_t w, std::uint32_t h) { return std::to_string(w) + "x" + std::to_string(h); }

}  // namespace

Dataset::Dataset(Dataset&& other) noexcept
    : path_(std::move(other.path_)),
      data_(std::exchange(other.data_, nullptr)),
      bytes_(std::exchange(other.bytes_, 0)),
      info_(std::move(other.info_)),
      index_(std::move(other.index_)) {}

Dataset& Dataset::operator=(Dataset&& other) noexcept {
  if (this != &other) {
    close();
    path_ = std::move(other.path_);
    data_ = std::exchange(other.data_, nullptr);
    bytes_ = std::exchange(other.bytes_, 0);
    info_ = std::move(other.info_);
    index_ = std::move(other.index_);
  }
  return *this;
}

Dataset::~Dataset() { close(); }

void Dataset::close() noexcept {
  if (data_ != nullptr) ::munmap(const_cast<std::uint8_t*>(data_), bytes_);
  data_ = nullptr;
  bytes_ = 0;
}

Dataset Dataset::open(const std::filesystem::path& path) {
  const std::string name = path.string();
  // O_NONBLOCK: opening a FIFO must not wait for a writer; it is rejected below.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw DataError(name + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const std::string cause = std::strerror(errno);
    ::close(fd);
    throw DataError(name + ": cannot stat: " + cause);
  }
  if (S_ISDIR(st.st_mode)) {
    ::close(fd);
    throw DataError(name + ": is a directory; a dataset split is a file such as " + name + "/train.ptnd");
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    throw DataError(name + ": not a regular file");
  }
  if (st.st_size == 0) {
    ::close(fd);
    throw DataError(name + ": empty file, not a PTN dataset");
  }
  Dataset d;
  d.path_ = path;
  const auto bytes = static_cast<std::size_t>(st.st_size);
  void* map = ::mmap(nullptr, bytes, PROT_READ, MAP_PRIVATE, fd, 0);
  const int map_errno = errno;
  ::close(fd);  // the mapping keeps the file alive
  if (map == MAP_FAILED) throw DataError(name + ": cannot map: " + std::strerror(map_errno));
  d.data_ = static_cast<const std::uint8_t*>(map);
  d.bytes_ = bytes;

  const std::span<const std::uint8_t> file(d.data_, d.bytes_);
  DecodedHeader h = decode_header(file, name);
  d.info_ = std::move(h.info);
  // The header check bounded record_count by the file size: the index lies inside it.
  d.index_.resize(h.counts.record_count);
  std::uint64_t end = h.header_bytes;  // records are in order and do not overlap
  for (std::size_t i = 0; i < d.index_.size(); ++i) {
    IndexEntry& e = d.index_[i];
    e = decode_index_entry(d.data_ + h.counts.index_offset + i * kIndexEntryBytes);
    const std::string what = name + ": index entry " + std::to_string(i);
    if (e.category >= d.info_.categories.size())
      throw DataError(what + ": category " + std::to_string(e.category) + " not in the table of " +
                      std::to_string(d.info_.categories.size()));
    if (e.model_id_bytes == 0 || e.model_id_bytes > kMaxModelIdBytes || e.source_bytes > kMaxSourceBytes)
      throw DataError(what + ": string lengths " + std::to_string(e.model_id_bytes) + ", " +
                      std::to_string(e.source_bytes) + " out of range");
    if (e.size != record_layout(d.info_, e.model_id_bytes, e.source_bytes).size)
      throw DataError(what + ": size " + std::to_string(e.size) + " does not match the header's sizes");
    if (e.offset % 8 != 0 || e.offset < end || e.offset > h.counts.index_offset ||
        e.size > h.counts.index_offset - e.offset)
      throw DataError(what + ": offset " + std::to_string(e.offset) + " outside the record area or out of order");
    end = e.offset + e.size;
  }
  return d;
}

RecordView Dataset::record(std::size_t i) const {
  if (i >= index_.size())
    throw DataError(path_.string() + ": record " + std::to_string(i) + " out of range (" +
                    std::to_string(index_.size()) + " records)");
  const IndexEntry& e = index_[i];
  const std::uint8_t* b = data_ + e.offset;  // open() checked [offset, offset + size) is inside
  if (!std::equal(kRecordMagic.begin(), kRecordMagic.end(), b) || le::load_u32(b + 4) != e.category ||
      le::load_u32(b + 8) != e.model_id_bytes || le::load_u32(b + 12) != e.source_bytes)
    throw DataError(path_.string() + ": record " + std::to_string(i) + ": metadata disagrees with the index");
  const RecordLayout l = record_layout(info_, e.model_id_bytes, e.source_bytes);
  const std::uint32_t k = info_.view_count();
  RecordView r;
  r.category = e.category;
  r.category_name = info_.categories[e.category];
  const char* strings = reinterpret_cast<const char*>(b + kRecordFixedBytes);
  r.model_id = std::string_view(strings, e.model_id_bytes);
  r.source = std::string_view(strings + e.model_id_bytes, e.source_bytes);
  r.images = std::span(b + l.images_offset, k * l.image_bytes);
  r.masks = std::span(b + l.masks_offset, k * l.mask_bytes);
  r.voxels = std::span(b + l.voxels_offset, l.voxel_bytes);
  r.view_count = k;
  r.voxel_resolution = info_.voxel_resolution;
  r.image_width = info_.image_width;
  r.image_height = info_.image_height;
  r.image_channels = info_.image_channels;
  r.mask_width = info_.mask_width;
  r.mask_height = info_.mask_height;
  r.image_bytes = l.image_bytes;
  r.mask_bytes = l.mask_bytes;
  return r;
}

void Dataset::verify_record(std::size_t i) const {
  if (i >= index_.size())
    throw DataError(path_.string() + ": record " + std::to_string(i) + " out of range (" +
                    std::to_string(index_.size()) + " records)");
  const IndexEntry& e = index_[i];
  if (crc32c(std::span(data_ + e.offset, e.size)) != e.checksum)
    throw DataError(path_.string() + ": record " + std::to_string(i) + ": checksum mismatch (corrupt record)");
}

void Dataset::verify() const {
  for (std::size_t i = 0; i < index_.size(); ++i) verify_record(i);
}

void Dataset::check_compatible(const ExpectedLayout& x) const {
  const DatasetInfo& in = info_;
  auto mismatch = [&](const std::string& field, const std::string& has, const std::string& wants) {
    throw DataError(path_.string() + ": incompatible " + field + ": the dataset has " + has + ", expected " + wants);
  };
  if (in.image_width != x.image_size || in.image_height != x.image_size)
    mismatch("image size", size_text(in.image_width, in.image_height), size_text(x.image_size, x.image_size));
  if (in.image_channels != x.image_channels)
    mismatch("image channels", std::to_string(in.image_channels), std::to_string(x.image_channels));
  if (in.mask_width != x.mask_size || in.mask_height != x.mask_size)
    mismatch("mask size", size_text(in.mask_width, in.mask_height), size_text(x.mask_size, x.mask_size));
  if (in.voxel_resolution != x.voxel_resolution)
    mismatch("voxel resolution", std::to_string(in.voxel_resolution), std::to_string(x.voxel_resolution));
  if (in.view_count() != x.view_count)
    mismatch("view count", std::to_string(in.view_count()), std::to_string(x.view_count));
  if (!x.views.empty()) {
    if (x.views.size() != in.views.size())
      mismatch("view count", std::to_string(in.view_count()), std::to_string(x.views.size()));
    for (std::size_t k = 0; k < x.views.size(); ++k)
      if (!close_enough(in.views[k].azimuth, x.views[k].azimuth, x.tolerance) ||
          !close_enough(in.views[k].elevation, x.views[k].elevation, x.tolerance))
        mismatch(
            "view " + std::to_string(k),
            "azimuth " + std::to_string(in.views[k].azimuth) + " elevation " + std::to_string(in.views[k].elevation),
            "azimuth " + std::to_string(x.views[k].azimuth) + " elevation " + std::to_string(x.views[k].elevation));
  }
  const std::pair<const char*, std::pair<double, double>> camera[] = {
      {"camera focal", {in.camera.focal, x.camera.focal}},
      {"camera distance", {in.camera.distance, x.camera.distance}},
      {"camera near", {in.camera.near, x.camera.near}},
      {"camera far", {in.camera.far, x.camera.far}},
  };
  for (const auto& [field, values] : camera)
    if (!close_enough(values.first, values.second, x.tolerance))
      mismatch(field, std::to_string(values.first), std::to_string(values.second));
}

Volume unpack_volume(const RecordView& record) {
  Volume v(record.voxel_resolution);
  unpack_volume(record, std::span<std::uint8_t>(v.voxels));
  return v;
}

namespace {

template <typename T>
void unpack_bits(const RecordView& record, std::span<T> out) {
  const std::size_t n = record.voxel_resolution;
  if (out.size() != n * n * n || record.voxels.size() * 8 < out.size())
    throw DataError("unpack_volume: output holds " + std::to_string(out.size()) + " voxels, the record " +
                    std::to_string(n) + "^3");
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = static_cast<T>((record.voxels[i / 8] >> (i % 8)) & 1u);
}

}  // namespace

void unpack_volume(const RecordView& record, std::span<std::uint8_t> out) { unpack_bits(record, out); }
void unpack_volume(const RecordView& record, std::span<float> out) { unpack_bits(record, out); }

void unpack_mask(const RecordView& record, std::uint32_t k, std::span<float> out) {
  if (k >= record.view_count || out.size() != record.mask_bytes)
    throw DataError("unpack_mask: view " + std::to_string(k) + " of " + std::to_string(record.view_count) + " into " +
                    std::to_string(out.size()) + " floats, need " + std::to_string(record.mask_bytes));
  const auto m = record.mask(k);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = static_cast<float>(m[i]) / 255.0f;
}

void unpack_image(const RecordView& record, std::uint32_t k, std::span<float> out) {
  if (k >= record.view_count || out.size() != record.image_bytes)
    throw DataError("unpack_image: view " + std::to_string(k) + " of " + std::to_string(record.view_count) + " into " +
                    std::to_string(out.size()) + " floats, need " + std::to_string(record.image_bytes));
  const auto im = record.image(k);
  const std::size_t c = record.image_channels;
  const std::size_t plane = std::size_t{record.image_width} * record.image_height;
  for (std::size_t p = 0; p < plane; ++p)
    for (std::size_t ch = 0; ch < c; ++ch) out[ch * plane + p] = static_cast<float>(im[p * c + ch]) / 255.0f;
}

}  // namespace ptn::data
