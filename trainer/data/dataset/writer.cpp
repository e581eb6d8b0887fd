#include "trainer/data/dataset/writer.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "trainer/data/dataset/crc32c.h"
#include "trainer/data/error.h"

namespace ptn::data {
namespace {

std::string errno_text() { return std::strerror(errno); }

}  // namespace

DatasetWriter::~DatasetWriter() { abandon(); }

void DatasetWriter::abandon() noexcept {
  if (fd_ < 0) return;
  ::close(fd_);
  fd_ = -1;
  ::unlink(tmp_.c_str());  // only ever the temporary file
  index_.clear();
}

void DatasetWriter::fail_io(const std::string& what) {
  const std::string message = tmp_.string() + ": " + what + ": " + errno_text();
  abandon();
  throw DataError(message);
}

void DatasetWriter::open(const std::filesystem::path& path, DatasetInfo info) {
  if (is_open()) throw DataError(path.string() + ": writer already open for " + path_.string());
  validate_info(info, path.string());
  path_ = path;
  tmp_ = path.string() + ".tmp";
  info_ = std::move(info);
  index_.clear();
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw DataError(tmp_.string() + ": cannot create: " + errno_text());
  // The header is written last, once the record count and index offset are known.
  const std::vector<std::uint8_t> placeholder(header_bytes(info_), 0);
  end_ = 0;
  write_all(placeholder.data(), placeholder.size(), 0);
  end_ = placeholder.size();
}

void DatasetWriter::write_all(const std::uint8_t* data, std::size_t n, std::uint64_t offset) {
  while (n > 0) {
    const ssize_t w = ::pwrite(fd_, data, n, static_cast<off_t>(offset));
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) fail_io("write failed");
    data += w;
    n -= static_cast<std::size_t>(w);
    offset += static_cast<std::uint64_t>(w);
  }
}

void DatasetWriter::add(const DatasetRecord& r) {
  const std::string what = path_.string() + ": record " + std::to_string(index_.size()) + " ('" + r.model_id + "')";
  if (!is_open()) throw DataError(what + ": writer is not open");
  const auto cat = std::find(info_.categories.begin(), info_.categories.end(), r.category);
  if (cat == info_.categories.end()) throw DataError(what + ": category '" + r.category + "' is not in the info");
  if (r.model_id.empty() || r.model_id.size() > kMaxModelIdBytes)
    throw DataError(what + ": model id length " + std::to_string(r.model_id.size()) + " outside 1.." +
                    std::to_string(kMaxModelIdBytes));
  if (r.source.size() > kMaxSourceBytes)
    throw DataError(what + ": source longer than " + std::to_string(kMaxSourceBytes) + " bytes");
  const std::uint32_t k = info_.view_count();
  if (r.images.size() != k || r.masks.size() != k)
    throw DataError(what + ": " + std::to_string(r.images.size()) + " images and " + std::to_string(r.masks.size()) +
                    " masks, the info has " + std::to_string(k) + " views");
  auto check_image = [&](const Image& im, const char* kind, std::size_t v, std::uint32_t w, std::uint32_t h,
                         std::uint32_t c) {
    if (im.width != w || im.height != h || im.channels != c || im.pixels.size() != std::size_t{w} * h * c)
      throw DataError(what + ": " + kind + " " + std::to_string(v) + " is " + std::to_string(im.width) + "x" +
                      std::to_string(im.height) + "x" + std::to_string(im.channels) + ", expected " +
                      std::to_string(w) + "x" + std::to_string(h) + "x" + std::to_string(c));
  };
  for (std::size_t v = 0; v < k; ++v) {
    check_image(r.images[v], "image", v, info_.image_width, info_.image_height, info_.image_channels);
    check_image(r.masks[v], "mask", v, info_.mask_width, info_.mask_height, 1);
  }
  const std::uint64_t n = info_.voxel_resolution;
  if (r.volume.size != n || r.volume.voxels.size() != n * n * n)
    throw DataError(what + ": volume is " + std::to_string(r.volume.size) + "^3, expected " + std::to_string(n) + "^3");
  if (std::any_of(r.volume.voxels.begin(), r.volume.voxels.end(), [](std::uint8_t v) { return v > 1; }))
    throw DataError(what + ": volume has voxels other than 0 and 1");

  const auto id_bytes = static_cast<std::uint32_t>(r.model_id.size());
  const auto source_bytes = static_cast<std::uint32_t>(r.source.size());
  const RecordLayout l = record_layout(info_, id_bytes, source_bytes);
  buffer_.assign(l.size, 0);  // zero padding everywhere
  std::uint8_t* b = buffer_.data();
  std::copy(kRecordMagic.begin(), kRecordMagic.end(), b);
  const auto category = static_cast<std::uint32_t>(cat - info_.categories.begin());
  for (int i = 0; i < 4; ++i) {
    b[4 + i] = static_cast<std::uint8_t>(category >> (8 * i));
    b[8 + i] = static_cast<std::uint8_t>(id_bytes >> (8 * i));
    b[12 + i] = static_cast<std::uint8_t>(source_bytes >> (8 * i));
  }
  std::copy(r.model_id.begin(), r.model_id.end(), b + kRecordFixedBytes);
  std::copy(r.source.begin(), r.source.end(), b + kRecordFixedBytes + id_bytes);
  for (std::size_t v = 0; v < k; ++v) {
    std::copy(r.images[v].pixels.begin(), r.images[v].pixels.end(), b + l.images_offset + v * l.image_bytes);
    std::copy(r.masks[v].pixels.begin(), r.masks[v].pixels.end(), b + l.masks_offset + v * l.mask_bytes);
  }
  // Bit i of the packed volume is voxel i = (d N + h) N + w, least significant bit first.
  std::uint8_t* packed = b + l.voxels_offset;
  for (std::size_t i = 0; i < r.volume.voxels.size(); ++i)
    packed[i / 8] |= static_cast<std::uint8_t>(r.volume.voxels[i] << (i % 8));

  IndexEntry e;
  e.offset = end_;
  e.size = l.size;
  e.category = category;
  e.checksum = crc32c(buffer_);
  e.model_id_bytes = id_bytes;
  e.source_bytes = source_bytes;
  write_all(buffer_.data(), buffer_.size(), end_);
  end_ += l.size;
  index_.push_back(e);
}

void DatasetWriter::finish() {
  if (!is_open()) throw DataError(path_.string() + ": finish() without open()");
  std::vector<std::uint8_t> index(index_.size() * kIndexEntryBytes);
  for (std::size_t i = 0; i < index_.size(); ++i) encode_index_entry(index.data() + i * kIndexEntryBytes, index_[i]);
  HeaderCounts counts;
  counts.record_count = index_.size();
  counts.index_offset = end_;
  counts.file_size = end_ + index.size();
  std::vector<std::uint8_t> header = encode_header(info_, counts);
  const std::uint32_t crc = header_checksum(header, index);
  for (int i = 0; i < 4; ++i) header[kHeaderChecksumOffset + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  write_all(index.data(), index.size(), end_);
  write_all(header.data(), header.size(), 0);
  if (::fsync(fd_) != 0) fail_io("fsync failed");
  if (::close(fd_) != 0) {
    fd_ = -1;
    ::unlink(tmp_.c_str());
    throw DataError(tmp_.string() + ": close failed: " + errno_text());
  }
  fd_ = -1;
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const std::string message = path_.string() + ": cannot rename " + tmp_.string() + " onto it: " + errno_text();
    ::unlink(tmp_.c_str());
    throw DataError(message);
  }
  // The rename is durable only once the directory entry is on disk.
  std::filesystem::path dir = path_.parent_path();
  if (dir.empty()) dir = ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) throw DataError(dir.string() + ": cannot open directory to fsync: " + errno_text());
  const int rc = ::fsync(dfd);
  ::close(dfd);
  if (rc != 0) throw DataError(dir.string() + ": fsync of directory failed: " + errno_text());
}

}  // namespace ptn::data
