#pragma once
/// \file
/// The `plane` block: `plane NAME { material M normal X Y Z point X Y Z }`; the normal is stored as
/// written (not normalised, never zero); unset normal is +y, unset point the origin (the parser
/// reads `material`, common to every object). `shape_loader` in scene/build.hpp makes a
/// `basic_plane` of it.
#include <photon/math/vec.hpp>
#include <photon/scene/block_reader.hpp>

#include <string_view>

namespace photon {

/// A plane block as read.
struct plane_description {
    dvec3 normal{0.0, 1.0, 0.0}; ///< non-zero, any length
    dvec3 point{0.0};
};

/// Reads `plane` blocks.
template <>
struct block_grammar<plane_description> {
    static constexpr std::string_view kind = "plane";
    static constexpr std::string_view attributes = "normal, point";
    plane_description value;

    bool read(block_reader& in, const scene_token& attr) {
        const std::string_view a = attr.text;
        if (a == "normal") value.normal = in.direction(attr, "normal");
        else if (a == "point") value.point = in.triple(attr);
        else return false;
        return true;
    }
};

} // namespace photon
