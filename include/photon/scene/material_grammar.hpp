#pragma once
/// \file
/// The `material` and `light` blocks:
/// `material NAME { ambient R G B diffuse R G B specular R G B alpha A ior N }` and
/// `light NAME { location X Y Z emissivity R G B }` (material.hpp says what the values mean).
#include <photon/scene/block_reader.hpp>
#include <photon/scene/material.hpp>

#include <string>
#include <string_view>

namespace photon {

/// Reads `material` blocks. A transmissive material (alpha > 0) needs an ior > 0.
template <>
struct block_grammar<material> {
    static constexpr std::string_view kind = "material";
    static constexpr std::string_view attributes = "ambient, diffuse, specular, alpha, ior";
    material value;

    bool read(block_reader& in, const scene_token& attr) {
        const std::string_view a = attr.text;
        if (a == "ambient") value.ambient = in.triple(attr);
        else if (a == "diffuse") value.diffuse = in.triple(attr);
        else if (a == "specular") value.specular = in.triple(attr);
        else if (a == "alpha") set(alpha_, value.alpha, in.number(attr));
        else if (a == "ior") set(ior_, value.ior, in.number(attr));
        else return false;
        return true;
    }
    void finish(const block_reader& in, const block& b) const {
        // Only a refracting material divides by its ior; the unset ior (1) is always valid, so a
        // bad ior here was written, and the error goes to its token.
        if (value.transmissive() && !(value.ior > 0.0))
            block_reader::fail(in.at(ior_.token), "expected a number > 0 after 'ior', got " +
                                                   block_reader::got(ior_.token) + " (" +
                                                   block_reader::describe(b) +
                                                   " is transmissive: alpha " +
                                                   std::string(alpha_.token->text) + ")");
    }

private:
    static void set(number_token& kept, double& field, const number_token& n) {
        kept = n;
        field = n.value;
    }
    number_token alpha_, ior_; ///< the last `alpha` and `ior` given, for the message
};

/// Reads `light` blocks.
template <>
struct block_grammar<light> {
    static constexpr std::string_view kind = "light";
    static constexpr std::string_view attributes = "location, emissivity";
    light value;

    bool read(block_reader& in, const scene_token& attr) {
        const std::string_view a = attr.text;
        if (a == "location") value.location = in.triple(attr);
        else if (a == "emissivity") value.emissivity = in.triple(attr);
        else return false;
        return true;
    }
};

} // namespace photon
