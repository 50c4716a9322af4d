#pragma once
/// \file
/// The `sphere` block: `sphere NAME { material M center X Y Z radius R }`; unset center is the
/// origin, radius 1 (the parser reads `material`, common to every object). `shape_loader` in
/// scene/build.hpp makes a `basic_sphere` of it.
#include <photon/math/vec.hpp>
#include <photon/scene/block_reader.hpp>

#include <string_view>

namespace photon {

/// A sphere block as read.
struct sphere_description {
    dvec3 center{0.0};
    double radius = 1.0; ///< > 0
};

/// Reads `sphere` blocks.
template <>
struct block_grammar<sphere_description> {
    static constexpr std::string_view kind = "sphere";
    static constexpr std::string_view attributes = "center, radius";
    sphere_description value;

    bool read(block_reader& in, const scene_token& attr) {
        const std::string_view a = attr.text;
        if (a == "center") value.center = in.triple(attr);
        else if (a == "radius") value.radius = in.positive(attr);
        else return false;
        return true;
    }
};

} // namespace photon
