// A .ptnd split, as ptn-train, ptn-eval and ptn-predict read it: open, then every record
// through every accessor. A DataError is fine, anything else is a bug. The header checksum
// is recomputed over the mutated bytes first: otherwise nearly every mutation would stop at
// the checksum, and the checks behind it would never be fuzzed.
#include <fcntl.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "fuzz_check.h"
#include "trainer/data/dataset/bytes.h"
#include "trainer/data/dataset/format.h"
#include "trainer/data/dataset/reader.h"
#include "trainer/data/error.h"

namespace {

namespace fs = std::filesystem;
using namespace ptn::data;

// Dataset::open maps a file: one file for the whole run, rewritten for each input.
const fs::path& input_path() {
  static const fs::path path = [] {
    std::string pattern = (fs::temp_directory_path() / "ptn_dataset_fuzz_XXXXXX").string();
    const int fd = ::mkstemp(pattern.data());
    if (fd < 0) std::abort();
    ::close(fd);
    std::atexit([] { fs::remove(input_path()); });
    return fs::path(pattern);
  }();
  return path;
}

void write_input(const std::vector<std::uint8_t>& bytes) {
  const int fd = ::open(input_path().c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
  if (fd < 0) std::abort();
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n <= 0) std::abort();
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
}

// Where the header and index say they are, if both lie in the file: the checksum's inputs.
void fix_header_checksum(std::vector<std::uint8_t>& b) {
  if (b.size() < kFixedHeaderBytes) return;
  const std::uint64_t header = le::load_u32(b.data() + 12), index = le::load_u64(b.data() + 24);
  if (header < kFixedHeaderBytes || header > b.size() || index > b.size()) return;
  const std::span<const std::uint8_t> all(b);
  le::store_u32(b.data() + kHeaderChecksumOffset, header_checksum(all.first(header), all.subspan(index)));
}

// Each record through each accessor; a record that disagrees with the index is skipped.
void read_everything(const Dataset& d) {
  const DatasetInfo& info = d.info();
  for (std::size_t i = 0; i < d.size(); ++i) {
    try {
      d.verify_record(i);
    } catch (const DataError&) {
    }
    try {
      const RecordView r = d.record(i);
      PTN_FUZZ_CHECK(r.category < info.categories.size() && r.category_name == info.categories[r.category]);
      PTN_FUZZ_CHECK(r.view_count == info.view_count() && !r.model_id.empty());
      const std::size_t n = info.voxel_resolution;
      PTN_FUZZ_CHECK(unpack_volume(r).voxels.size() == n * n * n);
      std::vector<float> mask(r.mask_bytes), image(r.image_bytes);
      for (std::uint32_t k = 0; k < r.view_count; ++k) {
        unpack_mask(r, k, mask);
        unpack_image(r, k, image);
      }
    } catch (const DataError&) {
    }
  }
  try {
    d.check_compatible(ExpectedLayout{});
  } catch (const DataError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::uint8_t> bytes(data, data + size);
  fix_header_checksum(bytes);
  write_input(bytes);
  try {
    read_everything(Dataset::open(input_path()));
  } catch (const DataError&) {
  }
  return 0;
}
