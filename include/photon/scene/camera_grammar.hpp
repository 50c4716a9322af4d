#pragma once
/// \file
/// The `camera` block: `camera NAME { pixeldim W H worlddim WW WH viewpoint X Y Z }` (camera.hpp
/// says what the values mean; unset ones keep the airball camera's).
#include <photon/scene/block_reader.hpp>
#include <photon/scene/camera.hpp>

#include <cmath>
#include <limits>
#include <string_view>

namespace photon {

/// Reads `camera` blocks.
template <>
struct block_grammar<camera> {
    static constexpr std::string_view kind = "camera";
    static constexpr std::string_view attributes = "pixeldim, worlddim, viewpoint";
    camera value;

    bool read(block_reader& in, const scene_token& attr) {
        const std::string_view a = attr.text;
        if (a == "pixeldim") {
            value.width = pixel_count(in, attr);
            value.height = pixel_count(in, attr);
        } else if (a == "worlddim") {
            value.world_width = in.positive(attr, 2);
            value.world_height = in.positive(attr, 2);
        } else if (a == "viewpoint") {
            const std::size_t from = in.position();
            value.viewpoint = in.triple(attr);
            // The eye looks toward -z through the image plane z = 0 (camera.hpp): an eye on or
            // behind that plane sees nothing of it.
            if (!(value.viewpoint.z > 0.0))
                block_reader::fail(in.at(&in.token(from + 2)),
                                   "expected a viewpoint in front of the image plane (z > 0) after "
                                   "'viewpoint', got " + block_reader::quote(in.spelled(from)));
        } else {
            return false;
        }
        return true;
    }

private:
    /// One side of `pixeldim`. The spec rejects <= 0; we also reject 1, because pixel (i, j) is
    /// at i/(W-1)·WW, j/(H-1)·WH: a one-pixel side would divide by zero.
    static int pixel_count(block_reader& in, const scene_token& attr) {
        const scene_token* t = in.take();
        const detail::number_result r = t ? detail::parse_number(t->text) : detail::number_result{};
        if (r.status != detail::number_status::ok || !(r.value >= 2.0) ||
            r.value > double(std::numeric_limits<int>::max()) || std::floor(r.value) != r.value)
            block_reader::fail(in.at(t), "expected 2 integers >= 2 after " +
                                             block_reader::quote(attr.text) + ", got " +
                                             block_reader::got(t));
        return static_cast<int>(r.value);
    }
};

} // namespace photon
