#pragma once
// The plot renderer's built-in 5x7 pixel font (ASCII 32..126), so that drawing text needs no
// font library. Each glyph sits in a 6x8 cell (one column and one row of spacing).

#include <cstdint>

namespace mpcue::detail {

inline constexpr int kGlyphWidth = 5;
inline constexpr int kGlyphHeight = 7;
inline constexpr int kCellWidth = 6;
inline constexpr int kCellHeight = 8;

/// The glyph's kGlyphHeight rows, top first; bit (kGlyphWidth - 1 - column) set where inked.
const std::uint8_t* glyph_rows(char c);

}  // namespace mpcue::detail
