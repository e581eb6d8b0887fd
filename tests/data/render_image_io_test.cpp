// write_png / read_image / decode_image: round trips, alpha, and errors on bad bytes.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "trainer/data/error.h"
#include "trainer/data/render/image_io.h"
#include "trainer/data/render/stb_guard.h"
#include "trainer/data/rng.h"

namespace ptn::data {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir() {
  const fs::path dir = fs::path(testing::TempDir()) / "ptn_render_io_test";
  fs::create_directories(dir);
  return dir;
}

std::vector<std::uint8_t> file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

Image gradient(std::uint32_t w, std::uint32_t h, std::uint32_t c) {
  Image img(w, h, c);
  for (std::size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = static_cast<std::uint8_t>((i * 37 + i / 7) % 256);
  return img;
}

// Expects a DataError whose message names `name` and says it is not a readable image.
template <class F>
void expect_unreadable(F&& f, const std::string& name) {
  try {
    f();
    ADD_FAILURE() << name << ": no error";
  } catch (const DataError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(name), std::string::npos) << what;
    EXPECT_NE(what.find("not a readable image ("), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(ImageIo, PngRoundTripIsExact) {
  for (const std::uint32_t c : {1u, 3u}) {
    const Image img = gradient(37, 21, c);
    const fs::path path = temp_dir() / ("round_trip_" + std::to_string(c) + ".png");
    write_png(path, img);
    const Image back = read_image(path);
    EXPECT_EQ(back.width, 37u);
    EXPECT_EQ(back.height, 21u);
    EXPECT_EQ(back.channels, c);
    EXPECT_EQ(back.pixels, img.pixels);
    EXPECT_EQ(decode_image(file_bytes(path), "mem").pixels, img.pixels);
  }
}

TEST(ImageIo, AlphaIsCompositedOnWhite) {
  // Written by hand with zlib (not stb): row 0 red, green, blue; row 1 transparent,
  // half-transparent black (alpha 128), opaque (200, 100, 50).
  const Image img = read_image(fs::path(PTN_TEST_FILES) / "render_rgba_3x2.png");
  ASSERT_EQ(img.width, 3u);
  ASSERT_EQ(img.height, 2u);
  ASSERT_EQ(img.channels, 3u);
  const std::vector<std::uint8_t> expected{255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255, 127, 127, 127, 200, 100, 50};
  EXPECT_EQ(img.pixels, expected);
}

TEST(ImageIo, ReadsBmp) {
  // A 2x1 24-bit BMP: rows bottom-up, BGR, padded to 4 bytes.
  std::vector<std::uint8_t> bmp{'B', 'M', 62, 0, 0, 0, 0, 0, 0,    0,    54, 0,  0,    0,  // file header
                                40,  0,   0,  0, 2, 0, 0, 0, 1,    0,    0,  0,  1,    0,    24, 0,
                                0,   0,   0,  0, 8, 0, 0, 0, 0x13, 0x0b, 0,  0,  0x13, 0x0b, 0,  0,
                                0,   0,   0,  0, 0, 0, 0, 0, 10,   20,   30, 40, 50,   60,   0,  0};
  const Image img = decode_image(bmp, "two.bmp");
  ASSERT_EQ(img.width, 2u);
  ASSERT_EQ(img.channels, 3u);
  EXPECT_EQ(img.pixels, (std::vector<std::uint8_t>{30, 20, 10, 60, 50, 40}));
}

TEST(ImageIo, ReadsJpeg) {
  const Image img = read_image(fs::path(PTN_TEST_FILES) / "render_gradient_5x4.jpg");
  EXPECT_EQ(img.width, 5u);
  EXPECT_EQ(img.height, 4u);
  EXPECT_EQ(img.channels, 3u);
}

// Found by tests/fuzz/image_fuzz.cpp (corpus/image/crash_jpeg_huffman_counts.jpg): stb_image
// 2.27 builds a Huffman table of any code count and writes past its 256-entry arrays.
TEST(ImageIo, RefusesJpegHuffmanTablesOfMoreThan256Codes) {
  // SOI, a DHT of one table whose 16 counts of 32 make 512 codes, EOI; filled in place, since
  // GCC 12 warns falsely (-Warray-bounds) on insert here.
  std::vector<std::uint8_t> jpeg(7 + 16 + 2, 32);
  const std::uint8_t head[] = {0xff, 0xd8, 0xff, 0xc4, 0x00, 0x13, 0x00};
  std::copy(std::begin(head), std::end(head), jpeg.begin());
  jpeg[23] = 0xff;
  jpeg[24] = 0xd9;
  expect_unreadable([&] { decode_image(jpeg, "huffman.jpg"); },
                    "huffman.jpg: not a readable image (corrupt JPEG: a Huffman table of 512 codes");
}

// Found by tests/fuzz/image_fuzz.cpp (corpus/image/oom_png_idat_length.png): stb_image 2.27
// sizes its buffer from an IDAT chunk's length before reading it, 2 GiB for a 145-byte file.
TEST(ImageIo, RefusesPngChunksRunningPastTheEnd) {
  const std::vector<std::uint8_t> png{0x89, 'P',  'N', 'G',  '\r', '\n', 0x1a, '\n',  // signature
                                      0,    0,    0,   13,   'I',  'H',  'D',  'R',  0,    0,
                                      0,    2,    0,   0,    0,    2,                              // 2x2
                                      8,    0,    0,   0,    0,    0,    0,    0,    0,            // grey, CRC 0
                                      0x40, 0x40, 0,   0x45, 'I',  'D',  'A',  'T',  0x78, 0x5e};  // 1 GB claimed
  expect_unreadable([&] { decode_image(png, "idat.png"); },
                    "idat.png: not a readable image (corrupt PNG: a chunk of 1077936197 bytes");
}

// Found by tests/fuzz/image_fuzz.cpp (corpus/image/timeout_bmp_8965x9476.bmp): a header
// claiming more pixels than the file could hold had stb fill them all, 5 s and 1 GB here.
TEST(ImageIo, RefusesMorePixelsThanTheFileCanHold) {
  const std::vector<std::uint8_t> bmp{'B', 'M',  62,   0,  0,    0,    0, 0, 0,    0,    54, 0, 0,    0,  // file header
                                      40,  0,    0,    0,  0x05, 0x23, 0, 0, 0x04, 0x25, 0,  0,           // 8965 x 9476
                                      1,   0,    24,   0,  0,    0,    0, 0, 8,    0,    0,  0, 0x13, 0x0b, 0,
                                      0,   0x13, 0x0b, 0,  0,    0,    0, 0, 0,    0,    0,  0, 0,    10,   20,
                                      30,  40,   50,   60, 0,    0};
  expect_unreadable([&] { decode_image(bmp, "big.bmp"); },
                    "big.bmp: not a readable image (8965x9476 is more than a 62-byte file");
}

// Found by tests/fuzz/image_fuzz.cpp (corpus/image/crash_jpeg_undefined_table.jpg): stb_image
// 2.27 decodes a scan with a Huffman table no DHT defined, indexing with uninitialised memory.
TEST(ImageIo, RefusesJpegScansWithUndefinedHuffmanTables) {
  const std::vector<std::uint8_t> jpeg{
      0xff, 0xd8,                                                                           // SOI
      0xff, 0xc0, 0,   11, 8,    0, 8,    0, 8,  1, 1, 0x11, 0,                             // SOF0: 8x8, 1 component
      0xff, 0xc4, 0,   20, 0x00, 1, 0,    0, 0,  0, 0, 0,    0, 0, 0, 0, 0, 0, 0, 0, 0, 0,  // DHT: DC 0 only
      0xff, 0xda, 0,   8,  1,    1, 0x00, 0, 63, 0,                                         // SOS: DC 0 and AC 0
      0x00, 0xff, 0xd9};
  expect_unreadable([&] { decode_image(jpeg, "tables.jpg"); },
                    "tables.jpg: not a readable image (corrupt JPEG: a scan uses Huffman table AC 0");
}

// Found by tests/fuzz/image_fuzz.cpp (corpus/image/ub_jpeg_scan_ends_early.jpg, a 16x16 noise
// JPEG cut inside its scan and closed with EOI): stb_image 2.27 shifts a zero by 32 bits or
// more once the scan runs out (tests/sanitizers/ubsan_ignorelist.txt says why that is
// harmless). The missing data decode as zero bits, as libjpeg does; under UBSan this test
// also checks that nothing else in stb's decoder is undefined on such input.
TEST(ImageIo, JpegScanEndingEarlyDecodes) {
  const Image img = read_image(fs::path(PTN_FUZZ_CORPUS) / "image" / "ub_jpeg_scan_ends_early.jpg");
  EXPECT_EQ(img.width, 16u);
  EXPECT_EQ(img.height, 16u);
  EXPECT_EQ(img.pixels.size(), 16u * 16u * img.channels);
}

// Found by tests/fuzz/image_fuzz.cpp (corpus/image/ub_png_empty_first_idat.png): stb_image
// 2.27 reads an empty first IDAT chunk to a null pointer plus zero (undefined in C). Empty
// IDAT chunks hold nothing and are left out before stb sees the file: the image is the same.
TEST(ImageIo, EmptyIdatChunksAreSkipped) {
  const fs::path path = temp_dir() / "idat.png";
  const Image original = gradient(7, 5, 3);
  write_png(path, original);
  const std::vector<std::uint8_t> written = file_bytes(path);
  EXPECT_TRUE(png_without_empty_idat(written).empty());  // nothing to leave out
  std::vector<std::uint8_t> png = written;
  const std::uint8_t empty_idat[] = {0, 0, 0, 0, 'I', 'D', 'A', 'T', 0x35, 0xaf, 0x06, 0x1e};
  const auto ihdr_end = png.begin() + 8 + 12 + 13;  // signature, then IHDR's 13 bytes
  png.insert(ihdr_end, std::begin(empty_idat), std::end(empty_idat));
  png.insert(png.end() - 12, std::begin(empty_idat), std::end(empty_idat));  // and one before IEND
  EXPECT_EQ(png_without_empty_idat(png), written);
  const Image img = decode_image(png, "idat.png");
  EXPECT_EQ(img.width, original.width);
  EXPECT_EQ(img.height, original.height);
  EXPECT_EQ(img.pixels, original.pixels);
}

TEST(ImageIo, ErrorsNameTheFile) {
  expect_unreadable([] { read_image(fs::path(PTN_TEST_FILES) / "render_not_an_image.txt"); },
                    "render_not_an_image.txt");
  expect_unreadable([] { read_image(temp_dir()); }, temp_dir().string());
  expect_unreadable([] { read_image(temp_dir() / "missing.png"); }, "missing.png");
  expect_unreadable([] { read_image("/dev/null"); }, "/dev/null");  // not a regular file
  // Truncated: a valid header, half the data.
  const fs::path full = temp_dir() / "full.png";
  write_png(full, gradient(64, 64, 3));
  auto bytes = file_bytes(full);
  for (const std::size_t keep : {bytes.size() / 2, std::size_t{40}, std::size_t{8}, std::size_t{3}}) {
    const fs::path cut = temp_dir() / "truncated.png";
    std::ofstream(cut, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(keep));
    expect_unreadable([&] { read_image(cut); }, "truncated.png");
  }
  expect_unreadable([] { decode_image({}, "empty.png"); }, "empty.png");
}

TEST(ImageIo, RejectsHugeImagesFromTheHeader) {
  // A grey PNG header claiming 17000 x 17000 pixels (which stb itself would accept) and
  // nothing else: refused from the header, before decoding.
  std::vector<std::uint8_t> png{0x89, 'P', 'N', 'G',  '\r', '\n', 0x1a, '\n', 0,    0, 0, 13, 'I', 'H', 'D',
                                'R',  0,   0,   0x42, 0x68, 0,    0,    0x42, 0x68, 8, 0, 0,  0,   0};
  png.insert(png.end(), {0, 0, 0, 0});  // CRC (stb does not check it)
  try {
    decode_image(png, "huge.png");
    ADD_FAILURE() << "no error";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("17000x17000"), std::string::npos) << e.what();
  }
}

TEST(ImageIo, MutatedFilesNeverCrash) {
  // A small in-process fuzz: flipped, cut and random bytes either decode or throw DataError.
  const fs::path path = temp_dir() / "seed.png";
  write_png(path, gradient(16, 12, 3));
  const auto seed = file_bytes(path);
  Rng rng(1234);
  int decoded = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    auto bytes = seed;
    const int flips = 1 + static_cast<int>(rng.below(8));
    for (int f = 0; f < flips; ++f)
      bytes[rng.below(static_cast<std::uint32_t>(bytes.size()))] = static_cast<std::uint8_t>(rng.next());
    if (rng.chance(0.3)) bytes.resize(rng.below(static_cast<std::uint32_t>(bytes.size())) + 1);
    try {
      const Image img = decode_image(bytes, "fuzz.png");
      ASSERT_EQ(img.pixels.size(), std::size_t{img.width} * img.height * img.channels);
      ++decoded;
    } catch (const DataError&) {
    }
  }
  EXPECT_GT(decoded, 0);  // some mutations (in pixel data) still decode
}

TEST(ImageIo, WriteErrorsNameThePath) {
  const fs::path missing = temp_dir() / "no_such_dir" / "x.png";
  try {
    write_png(missing, gradient(4, 4, 3));
    ADD_FAILURE() << "no error";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
  EXPECT_THROW(write_png(temp_dir() / "empty.png", Image()), DataError);
  EXPECT_THROW(write_png(temp_dir(), gradient(4, 4, 3)), DataError);  // a directory
}

}  // namespace
}  // namespace ptn::data
