// gif.h: a small animated GIF (GIF89a) writer for the simulation's
// animation: a fixed palette (a 6 x 6 x 6 colour cube and 40 greys, nearest
// level, no dithering), LZW-compressed full frames, looping for ever. Debug
// pictures are flat colours, so the fixed palette loses little.
#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "navcore/status.h"

namespace navcore::sim {

class GifWriter {
 public:
  /// Starts a file of width x height pixels [Limit: 1..65535]; `delay_cs` is
  /// each frame's display time in hundredths of a second.
  Status open(const std::string& path, int width, int height, int delay_cs);
  /// Appends a frame: width * height pixels, 4 bytes each (R, G, B, A; alpha ignored).
  Status add_frame(const std::vector<std::uint8_t>& rgba);
  /// Writes the trailer and closes the file.
  Status close();
  int frames() const { return frames_; }
  bool is_open() const { return out_.is_open(); }

 private:
  std::ofstream out_;
  std::string path_;
  int width_ = 0, height_ = 0, delay_cs_ = 0, frames_ = 0;
};

/// The palette index of a colour: the nearest grey for near-greys (channels
/// within 24 of each other), else the nearest level per channel.
std::uint8_t gif_palette_index(std::uint8_t r, std::uint8_t g, std::uint8_t b);
/// GIF LZW compression of palette indices with 8-bit minimum code size; the
/// result is the code stream before it is cut into sub-blocks.
std::vector<std::uint8_t> gif_lzw(const std::vector<std::uint8_t>& indices);

}  // namespace navcore::sim
