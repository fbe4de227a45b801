// gif.cpp: the animated GIF writer (see gif.h).
#include "gif.h"

#include <algorithm>

namespace navcore::sim {
namespace {

// Indices 0..215: a 6 x 6 x 6 colour cube; 216..255: 40 greys, so that the
// greys and near-greys debug pictures are full of keep their tone.
constexpr int kLevels = 6, kCube = kLevels * kLevels * kLevels, kGreys = 256 - kCube;

void put16(std::ofstream& out, int v) {
  out.put(static_cast<char>(v & 0xff));
  out.put(static_cast<char>((v >> 8) & 0xff));
}

int level(std::uint8_t v, int levels) { return (v * (levels - 1) + 127) / 255; }

// Packs variable-width codes least significant bit first, as GIF wants.
struct BitPacker {
  std::vector<std::uint8_t> bytes;
  std::uint32_t buffer = 0;
  int bits = 0;
  void put(int code, int width) {
    buffer |= static_cast<std::uint32_t>(code) << bits;
    bits += width;
    while (bits >= 8) {
      bytes.push_back(static_cast<std::uint8_t>(buffer & 0xff));
      buffer >>= 8;
      bits -= 8;
    }
  }
  void flush() {
    if (bits > 0) bytes.push_back(static_cast<std::uint8_t>(buffer & 0xff));
    buffer = 0;
    bits = 0;
  }
};

}  // namespace

std::uint8_t gif_palette_index(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  const int hi = std::max({r, g, b}), lo = std::min({r, g, b});
  if (hi - lo <= 24)
    return static_cast<std::uint8_t>(kCube + level(static_cast<std::uint8_t>((r + g + b) / 3), kGreys));
  return static_cast<std::uint8_t>((level(r, kLevels) * kLevels + level(g, kLevels)) * kLevels +
                                   level(b, kLevels));
}

std::vector<std::uint8_t> gif_lzw(const std::vector<std::uint8_t>& indices) {
  constexpr int kClear = 256, kEnd = 257, kMaxCode = 4096;
  // child[code * 256 + byte]: the code of string(code) + byte, or 0 (no code
  // is ever 0 as a child: children start at 258).
  std::vector<std::uint16_t> child(static_cast<std::size_t>(kMaxCode) * 256, 0);
  BitPacker bits;
  int width = 9, next = kEnd + 1;
  bits.put(kClear, width);
  if (indices.empty()) {
    bits.put(kEnd, width);
    bits.flush();
    return bits.bytes;
  }
  int prefix = indices[0];
  for (std::size_t i = 1; i < indices.size(); ++i) {
    const std::uint8_t c = indices[i];
    const std::size_t slot = static_cast<std::size_t>(prefix) * 256 + c;
    if (child[slot] != 0) {
      prefix = child[slot];
      continue;
    }
    bits.put(prefix, width);
    if (next < kMaxCode) {
      child[slot] = static_cast<std::uint16_t>(next);
      // The decoder widens its codes one code later than it adds them.
      if (next == (1 << width) && width < 12) ++width;
      ++next;
    } else {
      bits.put(kClear, width);  // table full: start again
      std::fill(child.begin(), child.end(), 0);
      width = 9;
      next = kEnd + 1;
    }
    prefix = c;
  }
  bits.put(prefix, width);
  bits.put(kEnd, width);
  bits.flush();
  return bits.bytes;
}

Status GifWriter::open(const std::string& path, int width, int height, int delay_cs) {
  if (width < 1 || height < 1 || width > 65535 || height > 65535)
    return Status::invalid(path + ": GIF size " + std::to_string(width) + "x" + std::to_string(height));
  out_.open(path, std::ios::binary);
  if (!out_) return Status::invalid(path + ": cannot open for writing");
  path_ = path;
  width_ = width;
  height_ = height;
  delay_cs_ = delay_cs;
  out_.write("GIF89a", 6);
  put16(out_, width);
  put16(out_, height);
  out_.put(static_cast<char>(0xF7));  // global colour table, 8 bits per channel, 256 entries
  out_.put(0);                        // background colour index
  out_.put(0);                        // square pixels
  for (int i = 0; i < 256; ++i) {
    if (i < kCube) {
      for (const int c : {i / (kLevels * kLevels), (i / kLevels) % kLevels, i % kLevels})
        out_.put(static_cast<char>(c * 255 / (kLevels - 1)));
    } else {
      const char grey = static_cast<char>((i - kCube) * 255 / (kGreys - 1));
      out_.put(grey).put(grey).put(grey);
    }
  }
  // NETSCAPE2.0 application extension: loop for ever.
  const unsigned char loop[] = {0x21, 0xFF, 0x0B, 'N', 'E',  'T',  'S',  'C',  'A', 'P',
                                'E',  '2',  '.',  '0', 0x03, 0x01, 0x00, 0x00, 0x00};
  out_.write(reinterpret_cast<const char*>(loop), sizeof loop);
  return out_ ? Status::success() : Status::invalid(path + ": write error");
}

Status GifWriter::add_frame(const std::vector<std::uint8_t>& rgba) {
  if (!out_.is_open()) return Status::invalid("GIF: add_frame before open");
  const std::size_t n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  if (rgba.size() != 4 * n)
    return Status::invalid(path_ + ": frame has " + std::to_string(rgba.size()) + " bytes, expected " +
                           std::to_string(4 * n));
  std::vector<std::uint8_t> indices(n);
  for (std::size_t i = 0; i < n; ++i)
    indices[i] = gif_palette_index(rgba[4 * i], rgba[4 * i + 1], rgba[4 * i + 2]);
  // Graphic control extension: the frame's delay, no transparency.
  const unsigned char gce[] = {0x21,
                               0xF9,
                               0x04,
                               0x00,
                               static_cast<unsigned char>(delay_cs_ & 0xff),
                               static_cast<unsigned char>((delay_cs_ >> 8) & 0xff),
                               0x00,
                               0x00};
  out_.write(reinterpret_cast<const char*>(gce), sizeof gce);
  out_.put(0x2C);  // image descriptor: the whole canvas, no local colour table
  put16(out_, 0);
  put16(out_, 0);
  put16(out_, width_);
  put16(out_, height_);
  out_.put(0);
  out_.put(8);  // LZW minimum code size
  const std::vector<std::uint8_t> data = gif_lzw(indices);
  for (std::size_t at = 0; at < data.size(); at += 255) {
    const std::size_t len = std::min<std::size_t>(255, data.size() - at);
    out_.put(static_cast<char>(len));
    out_.write(reinterpret_cast<const char*>(data.data() + at), static_cast<std::streamsize>(len));
  }
  out_.put(0);  // block terminator
  ++frames_;
  return out_ ? Status::success() : Status::invalid(path_ + ": write error");
}

Status GifWriter::close() {
  if (!out_.is_open()) return Status::success();
  out_.put(0x3B);
  out_.close();
  return out_ ? Status::success() : Status::invalid(path_ + ": write error");
}

}  // namespace navcore::sim
