#pragma once
// Shared by the keyed-emission tests: airball, and airball with a second light.
#include <photon/scene/build.hpp>
#include <photon/scene/parser.hpp>
#include <photon/scene/plane.hpp>
#include <photon/scene/scene.hpp>
#include <photon/scene/sphere.hpp>

namespace photon::test {

using airball_scene_t = scene<sphere, plane>;

/// airball.txt, read once.
inline const airball_scene_t& airball() {
    static const airball_scene_t s = make_scene<airball_scene_t>(read_scene_file(PHOTON_SCENES_DIR "/airball.txt"));
    return s;
}

/// Airball with a second, dimmer light on the left: each light owns its streams.
inline airball_scene_t airball_two_lights() {
    airball_scene_t s = airball();
    s.add_light({"topleft", {2, 4.5, 0}, {0.5, 0.5, 0.5}});
    return s;
}

} // namespace photon::test
