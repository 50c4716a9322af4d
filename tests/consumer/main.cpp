// Uses the installed headers the way a user's program would: a scene from a string, both policy
// bundles, and a check that the requested photons stuck where they can. Exit 0 on success.
#include <photon/photon.hpp>

#include <cstdio>

int main() {
    const char* text = R"(
        light lamp { location 0 4 -3 emissivity 1 1 1 }
        material glass { alpha .5 ior 1.5 }
        material floor { diffuse .5 .5 .5 }
        sphere ball { material glass center 0 1.5 -3 radius 1 }
        plane ground { material floor normal 0 1 0 point 0 0 0 }
    )";
    using scene_t = photon::scene<photon::sphere, photon::plane>;
    const auto scene = photon::make_scene<scene_t>(photon::parse_scene(text, "consumer"));

    photon::photon_tracer<scene_t, photon::spec_bundle> spec(scene, {.seed = 3});
    const auto a = spec.shoot({.caustic = 500, .global = 500});
    photon::photon_tracer<scene_t, photon::physical_bundle> physical(scene, {.seed = 3});
    const auto b = physical.shoot({.caustic = 500, .global = 500});

    const bool ok = a.caustic.stats.stored == 500 && a.global.stats.stored == 500 &&
                    b.caustic.stats.stored == 500 && b.global.stats.stored == 500;
    // Every caustic photon lies on the floor (the only opaque surface), y = 0.
    bool on_floor = true;
    for (const auto& p : a.caustic.photons) on_floor = on_floor && std::abs(p.position().y) < 1e-9;
    std::printf("consumer: spec %zu + %zu, physical %zu + %zu photons; caustic on the floor: %s\n",
                a.caustic.stats.stored, a.global.stats.stored, b.caustic.stats.stored,
                b.global.stats.stored, on_floor ? "yes" : "no");
    return ok && on_floor ? 0 : 1;
}
