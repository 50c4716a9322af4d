#pragma once
/// \file
/// False-colour pictures for photon-maps: a value a pixel, mapped on a log scale to viridis
/// (matplotlib's perceptually uniform map, sampled at nine points and interpolated), with a scale
/// bar on the right labelled in the values' unit by a 3x5 pixel font. Used only by the examples.
#include <photon/io/picture.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace photon::examples {

/// Viridis at t in [0, 1].
inline std::array<std::uint8_t, 3> viridis(double t) {
    static constexpr double stops[9][3] = {{68, 1, 84},    {71, 44, 122},  {59, 81, 139},
                                           {44, 113, 142}, {33, 144, 141}, {39, 173, 129},
                                           {92, 200, 99},  {170, 220, 50}, {253, 231, 37}};
    t = std::clamp(t, 0.0, 1.0) * 8.0;
    const int i = std::min(7, int(t));
    const double f = t - i;
    std::array<std::uint8_t, 3> out{};
    for (int c = 0; c < 3; ++c)
        out[std::size_t(c)] = std::uint8_t(std::lround(stops[i][c] + f * (stops[i + 1][c] - stops[i][c])));
    return out;
}

/// A 3x5 glyph (rows top to bottom, bit 2 the left column) for the characters labels use.
inline std::array<std::uint8_t, 5> glyph(char c) {
    switch (c) {
    case '0': return {7, 5, 5, 5, 7};
    case '1': return {2, 6, 2, 2, 7};
    case '2': return {7, 1, 7, 4, 7};
    case '3': return {7, 1, 7, 1, 7};
    case '4': return {5, 5, 7, 1, 1};
    case '5': return {7, 4, 7, 1, 7};
    case '6': return {7, 4, 7, 5, 7};
    case '7': return {7, 1, 1, 1, 1};
    case '8': return {7, 5, 7, 5, 7};
    case '9': return {7, 5, 7, 1, 7};
    case '.': return {0, 0, 0, 0, 2};
    case '-': return {0, 0, 7, 0, 0};
    case '+': return {0, 2, 7, 2, 0};
    case 'e': return {2, 5, 7, 4, 3};
    case 'W': return {5, 5, 7, 7, 5};
    case 'm': return {0, 6, 7, 5, 5};
    case '/': return {1, 1, 2, 4, 4};
    case '<': return {1, 2, 4, 2, 1};
    default: return {0, 0, 0, 0, 0};
    }
}

/// Draws `text` with its top-left corner at (x, y), each font pixel `scale` x `scale`.
inline void draw_text(raster& image, int x, int y, const std::string& text, int scale = 2,
                      std::array<std::uint8_t, 3> colour = {230, 230, 230}) {
    for (char c : text) {
        const auto g = glyph(c);
        for (int r = 0; r < 5; ++r)
            for (int col = 0; col < 3; ++col) {
                if (!((g[std::size_t(r)] >> (2 - col)) & 1)) continue;
                for (int dy = 0; dy < scale; ++dy)
                    for (int dx = 0; dx < scale; ++dx) {
                        const int px = x + col * scale + dx, py = y + r * scale + dy;
                        if (px < 0 || py < 0 || px >= image.width || py >= image.height) continue;
                        const std::size_t at = (std::size_t(py) * std::size_t(image.width) + std::size_t(px)) * 3;
                        for (int k = 0; k < 3; ++k) image.rgb[at + std::size_t(k)] = colour[std::size_t(k)];
                    }
            }
        x += 4 * scale;
    }
}

/// A value as a short label ("0.02", "1e-05").
inline std::string label(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.2g", v);
    return text;
}

/// The picture of `value` (row 0 on top), kind 1 pixels coloured by log10(value / top) over
/// `decades` decades (at or below top 10^-decades, and 0, the darkest colour; above top the
/// brightest); kind 0 hatched gray (no diffuse lobe); kind -1 black (nothing seen). A 100-pixel
/// panel on the right holds the scale bar, its decade ticks labelled, and the unit W/m2.
inline raster false_colour_picture(const std::vector<double>& value, const std::vector<int>& kind, int width,
                                   int height, double top, double decades) {
    constexpr int panel = 100;
    raster out{width + panel, height, std::vector<std::uint8_t>(std::size_t(width + panel) * std::size_t(height) * 3, 0)};
    const auto put = [&](int x, int y, std::array<std::uint8_t, 3> c) {
        const std::size_t at = (std::size_t(y) * std::size_t(out.width) + std::size_t(x)) * 3;
        for (int k = 0; k < 3; ++k) out.rgb[at + std::size_t(k)] = c[std::size_t(k)];
    };
    const auto position = [&](double v) { // 0 at the bottom of the scale, 1 at its top
        if (!(v > 0.0) || !(top > 0.0)) return 0.0;
        return std::clamp(1.0 + std::log10(v / top) / decades, 0.0, 1.0);
    };
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const std::size_t at = std::size_t(y) * std::size_t(width) + std::size_t(x);
            if (kind[at] == 1) put(x, y, viridis(position(value[at])));
            else if (kind[at] == 0) {
                const std::uint8_t g = (x + y) % 8 < 2 ? 150 : 80;
                put(x, y, {g, g, g});
            }
        }
    // The bar: from y0 (top) to y1 (bottom).
    const int bar_x = width + 12, bar_w = 14, y0 = 24, y1 = height - 12;
    if (y1 - y0 < 20) return out;
    for (int y = y0; y <= y1; ++y)
        for (int x = bar_x; x < bar_x + bar_w; ++x) put(x, y, viridis(double(y1 - y) / double(y1 - y0)));
    draw_text(out, width + 10, 6, "W/m2");
    if (!(top > 0.0)) {
        draw_text(out, bar_x + bar_w + 4, y1 - 5, "0");
        return out;
    }
    const double bottom = top * std::pow(10.0, -decades);
    const auto tick = [&](double v, bool with_label) {
        const int y = y1 - int(std::lround(position(v) * double(y1 - y0)));
        for (int x = bar_x + bar_w; x < bar_x + bar_w + 4; ++x) put(x, y, {230, 230, 230});
        if (with_label) draw_text(out, bar_x + bar_w + 6, y - 5, label(v));
    };
    tick(top, true);
    tick(bottom, true);
    for (int p = int(std::ceil(std::log10(bottom) - 1e-9)); p <= int(std::floor(std::log10(top) + 1e-9)); ++p) {
        const double v = std::pow(10.0, p);
        const double gap = std::min(std::fabs(std::log10(v / top)), std::fabs(std::log10(v / bottom))) / decades;
        tick(v, gap * double(y1 - y0) > 14.0); // no label that would overlap the ends'
    }
    return out;
}

} // namespace photon::examples
