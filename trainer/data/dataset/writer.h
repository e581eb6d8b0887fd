// Writes one split of a PTN dataset (docs/dataset.md): records are streamed to
// `<path>.tmp`, and finish() adds index and header and renames the file into place,
// so a reader never sees a half-written dataset.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "trainer/data/dataset/format.h"
#include "trainer/data/image.h"
#include "trainer/data/volume.h"

namespace ptn::data {

// One object as the pipeline produces it.
struct DatasetRecord {
  std::string category;       // one of DatasetInfo::categories
  std::string model_id;       // non-empty
  std::string source;         // provenance: the mesh path, a generator's parameters, ...
  std::vector<Image> images;  // one per view, image_width x image_height x image_channels
  std::vector<Image> masks;   // one per view, mask_width x mask_height x 1 (coverage 0..255)
  Volume volume;              // voxel_resolution^3, voxels 0 or 1
};

class DatasetWriter {
 public:
  DatasetWriter() = default;
  // Without finish(), removes the temporary file; a file at the final path is never touched.
  ~DatasetWriter();
  DatasetWriter(const DatasetWriter&) = delete;
  DatasetWriter& operator=(const DatasetWriter&) = delete;

  // Starts `path` (validating `info`); creates `<path>.tmp`, replacing a stale one.
  void open(const std::filesystem::path& path, DatasetInfo info);
  // Validates the record against the info (sizes, view count, category) and appends it.
  void add(const DatasetRecord& record);
  // Writes index and header, fsyncs, renames onto the final path and fsyncs the directory.
  void finish();

  // Records added so far.
  std::uint64_t size() const { return index_.size(); }
  // Between open() and finish().
  bool is_open() const { return fd_ >= 0; }
  const DatasetInfo& info() const { return info_; }

 private:
  void write_all(const std::uint8_t* data, std::size_t n, std::uint64_t offset);
  void abandon() noexcept;
  [[noreturn]] void fail_io(const std::string& what);

  std::filesystem::path path_, tmp_;
  DatasetInfo info_;
  int fd_ = -1;
  std::uint64_t end_ = 0;  // bytes written so far (header placeholder included)
  std::vector<IndexEntry> index_;
  std::vector<std::uint8_t> buffer_;  // one record, reused
};

}  // namespace ptn::data
