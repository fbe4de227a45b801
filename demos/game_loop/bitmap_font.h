// bitmap_font.h: a tiny built-in 5x7 pixel font (digits, capital letters and
// some punctuation), because SDL2 has no text rendering of its own.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace navcore::demo {

/// One glyph: 7 rows, the low 5 bits of each a row of pixels (bit 4 = leftmost).
using Glyph = std::array<std::uint8_t, 7>;

inline constexpr int kGlyphWidth = 5;
inline constexpr int kGlyphHeight = 7;
/// Horizontal advance per character, in font pixels (one column of spacing).
inline constexpr int kGlyphAdvance = 6;

/// The glyph of a character; lower-case letters use the capitals, anything
/// without a glyph draws as a hollow box.
const Glyph& glyph_for(char c);

/// Width of a line of text in font pixels (times the scale on screen).
inline int text_width(std::string_view text) { return static_cast<int>(text.size()) * kGlyphAdvance; }

}  // namespace navcore::demo
