// The PTN dataset file (.ptnd): one split, little-endian, versioned. Every byte is
// documented in docs/dataset.md; this header holds the constants, the per-file
// description (DatasetInfo) and the encoders/decoders shared by writer and reader.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "nn/camera.h"

namespace ptn::data {

inline constexpr std::array<std::uint8_t, 8> kDatasetMagic = {'P', 'T', 'N', 'D', '\r', '\n', 0x1A, '\n'};
inline constexpr std::array<std::uint8_t, 4> kRecordMagic = {'P', 'T', 'N', 'R'};
inline constexpr std::uint32_t kFormatVersion = 1;  // the version this code writes and the newest it reads

inline constexpr std::size_t kFixedHeaderBytes = 112;  // before the view and category tables
inline constexpr std::size_t kViewEntryBytes = 16;     // f64 azimuth, f64 elevation
inline constexpr std::size_t kIndexEntryBytes = 32;
inline constexpr std::size_t kRecordFixedBytes = 16;
inline constexpr std::size_t kHeaderChecksumOffset = 108;

// Limits, so that a corrupt or hostile header can never ask for absurd sizes.
inline constexpr std::uint32_t kMaxImageSide = 4096;
inline constexpr std::uint32_t kMaxVoxelResolution = 512;
inline constexpr std::uint32_t kMaxViews = 1024;
inline constexpr std::uint32_t kMaxCategories = 65536;
inline constexpr std::uint32_t kMaxCategoryBytes = 256;
inline constexpr std::uint32_t kMaxModelIdBytes = 1024;
inline constexpr std::uint32_t kMaxSourceBytes = 4096;

// What every record of a file shares: sizes, views, camera, category table.
struct DatasetInfo {
  std::uint32_t image_width = 64, image_height = 64, image_channels = 3;  // channels 1, 3 or 4
  std::uint32_t mask_width = 32, mask_height = 32;                        // the projector's resolution
  std::uint32_t voxel_resolution = 32;                                    // N of the N^3 volume
  std::vector<nn::View> views = nn::view_set();                           // view k of every record
  nn::Camera camera = nn::camera_preset();
  std::vector<std::string> categories;  // records refer to these by index

  std::uint32_t view_count() const { return static_cast<std::uint32_t>(views.size()); }
};

// Field by field, values exactly (a file gives back the very doubles written).
bool operator==(const DatasetInfo& a, const DatasetInfo& b);

// Throws DataError (prefixed by `what`) unless every field is within the format's limits.
void validate_info(const DatasetInfo& info, const std::string& what);

// Rounds up to a multiple of 8 (records, tables and sections are 8-byte aligned).
constexpr std::uint64_t pad8(std::uint64_t n) { return (n + 7) & ~std::uint64_t{7}; }

// Byte sizes of one record's sections; offsets are from the record's start.
struct RecordLayout {
  std::uint64_t image_bytes = 0;  // one view: H * W * C
  std::uint64_t mask_bytes = 0;   // one view: Hm * Wm
  std::uint64_t voxel_bytes = 0;  // ceil(N^3 / 8), bit-packed
  std::uint64_t images_offset = 0, masks_offset = 0, voxels_offset = 0;
  std::uint64_t size = 0;  // the whole record, padding included
};

// The layout of a record with the given string lengths (a validated info).
RecordLayout record_layout(const DatasetInfo& info, std::uint32_t model_id_bytes, std::uint32_t source_bytes);

// Bytes of the header, tables and padding included.
std::uint64_t header_bytes(const DatasetInfo& info);

// The fields of the fixed header besides the info.
struct HeaderCounts {
  std::uint64_t record_count = 0;
  std::uint64_t index_offset = 0;
  std::uint64_t file_size = 0;
};

// The header bytes with a zero checksum field (fill it in with the header+index CRC).
std::vector<std::uint8_t> encode_header(const DatasetInfo& info, const HeaderCounts& counts);

struct DecodedHeader {
  DatasetInfo info;
  HeaderCounts counts;
  std::uint64_t header_bytes = 0;
  std::uint32_t checksum = 0;
};

// The checksum of a file: CRC-32C of the header (its checksum field read as zero), then the index.
std::uint32_t header_checksum(std::span<const std::uint8_t> header, std::span<const std::uint8_t> index);

// Parses and validates the header at the start of `file` (the whole mapping): magic,
// version, sizes against the file, the header+index checksum, limits and tables.
DecodedHeader decode_header(std::span<const std::uint8_t> file, const std::string& name);

// One index entry: where a record is and what it should hash to.
struct IndexEntry {
  std::uint64_t offset = 0, size = 0;
  std::uint32_t category = 0, checksum = 0;
  std::uint32_t model_id_bytes = 0, source_bytes = 0;
};

// Writes the 32 bytes of an entry at out.
void encode_index_entry(std::uint8_t* out, const IndexEntry& entry);
// Reads the 32 bytes of an entry at in.
IndexEntry decode_index_entry(const std::uint8_t* in);

}  // namespace ptn::data
