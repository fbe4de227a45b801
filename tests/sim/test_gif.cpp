// The animation's GIF writer: its LZW stream decodes (with an independent
// decoder written from the GIF89a specification) back to the indices it was
// given, across table resets; palette indices pick the nearest levels; the
// file has the GIF89a structure.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "gif.h"

namespace {

using namespace navcore::sim;

// A plain GIF LZW decoder (8-bit minimum code size): codes LSB first,
// clear = 256, end = 257, width grows when the table reaches 2^width.
std::vector<std::uint8_t> decode(const std::vector<std::uint8_t>& data) {
  std::vector<std::vector<std::uint8_t>> table;
  auto reset = [&] {
    table.assign(258, {});
    for (int i = 0; i < 256; ++i) table[i] = {static_cast<std::uint8_t>(i)};
  };
  reset();
  std::vector<std::uint8_t> out;
  std::size_t bitpos = 0;
  int width = 9, prev = -1;
  auto read = [&](int w) {
    int code = 0;
    for (int b = 0; b < w; ++b, ++bitpos) {
      if (bitpos / 8 >= data.size()) return -1;
      code |= ((data[bitpos / 8] >> (bitpos % 8)) & 1) << b;
    }
    return code;
  };
  for (;;) {
    const int code = read(width);
    if (code < 0 || code == 257) break;
    if (code == 256) {
      reset();
      width = 9;
      prev = -1;
      continue;
    }
    std::vector<std::uint8_t> entry;
    if (code < static_cast<int>(table.size())) {
      entry = table[static_cast<std::size_t>(code)];
    } else {  // the KwKwK case
      EXPECT_EQ(code, static_cast<int>(table.size()));
      if (prev < 0) return {};
      entry = table[static_cast<std::size_t>(prev)];
      entry.push_back(entry.front());
    }
    if (prev >= 0 && table.size() < 4096) {
      std::vector<std::uint8_t> added = table[static_cast<std::size_t>(prev)];
      added.push_back(entry.front());
      table.push_back(added);
      if (table.size() == (1u << width) && width < 12) ++width;
    }
    out.insert(out.end(), entry.begin(), entry.end());
    prev = code;
  }
  return out;
}

TEST(GifLzw, RoundTripsFlatNoisyAndLongInputs) {
  std::mt19937 rng(3);
  std::vector<std::vector<std::uint8_t>> inputs = {
      {}, {7}, {1, 1, 1, 1, 1, 1, 1, 1, 1}, {0, 1, 0, 1, 0, 1, 0}};
  std::vector<std::uint8_t> flat(50000, 42), noisy(60000), stripes(120000);
  for (auto& v : noisy) v = static_cast<std::uint8_t>(rng() % 256);  // fills the table: resets
  for (std::size_t i = 0; i < stripes.size(); ++i) stripes[i] = static_cast<std::uint8_t>((i / 37) % 5);
  inputs.push_back(flat);
  inputs.push_back(noisy);
  inputs.push_back(stripes);
  for (const auto& in : inputs) EXPECT_EQ(decode(gif_lzw(in)), in) << "input of " << in.size();
  EXPECT_LT(gif_lzw(flat).size(), flat.size() / 50);  // flat colour compresses
}

TEST(GifPalette, GreysKeepTheirToneColoursTakeTheNearestCubeLevel) {
  EXPECT_EQ(gif_palette_index(0, 0, 0), 216);
  EXPECT_EQ(gif_palette_index(255, 255, 255), 255);
  EXPECT_EQ(gif_palette_index(84, 89, 102),
            216 + 14);  // the obstacle grey: mean 91, round(91 * 39 / 255) = 14
  EXPECT_EQ(gif_palette_index(0, 0, 255), 5);
  EXPECT_EQ(gif_palette_index(255, 0, 0), 5 * 36);
  EXPECT_EQ(gif_palette_index(200, 30, 80), 4 * 36 + 1 * 6 + 2);
}

TEST(GifWriter, WritesHeaderFramesAndTrailer) {
  const std::string path = (std::filesystem::temp_directory_path() / "navcore_gif_test.gif").string();
  GifWriter gif;
  ASSERT_TRUE(gif.open(path, 4, 3, 10).is_ok());
  std::vector<std::uint8_t> frame(4 * 3 * 4, 255);
  ASSERT_TRUE(gif.add_frame(frame).is_ok());
  frame[0] = 0;
  ASSERT_TRUE(gif.add_frame(frame).is_ok());
  EXPECT_FALSE(gif.add_frame(std::vector<std::uint8_t>(5)).is_ok());  // wrong size: a status
  ASSERT_TRUE(gif.close().is_ok());
  EXPECT_EQ(gif.frames(), 2);
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  ASSERT_GT(bytes.size(), 13u + 768u);
  EXPECT_EQ(bytes.substr(0, 6), "GIF89a");
  EXPECT_EQ(static_cast<unsigned char>(bytes[6]), 4);  // width, little-endian
  EXPECT_EQ(static_cast<unsigned char>(bytes[8]), 3);
  EXPECT_NE(bytes.find("NETSCAPE2.0"), std::string::npos);
  EXPECT_EQ(static_cast<unsigned char>(bytes.back()), 0x3B);
  std::filesystem::remove(path);
  GifWriter bad;
  EXPECT_FALSE(bad.open("/nonexistent-dir/a.gif", 4, 3, 10).is_ok());
}

}  // namespace
