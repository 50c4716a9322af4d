// The smallest use of photon: read a scene, shoot photons with the spec bundle, print a few.
//   photon-minimal scenes/airball.txt
#include <photon/photon.hpp>

#include <iostream>

int main(int argc, char** argv) {
    if (argc != 2) {
        std::cerr << "usage: photon-minimal SCENE\n";
        return 2;
    }
    try {
        using scene_t = photon::scene<photon::sphere, photon::plane>;
        const auto scene = photon::make_scene<scene_t>(photon::read_scene_file(argv[1]));
        photon::photon_tracer<scene_t, photon::spec_bundle> tracer(scene, {.seed = 1});
        const auto result = tracer.shoot({.caustic = 1000, .global = 1000});
        std::cout << result.caustic.stats.stored << " caustic and " << result.global.stats.stored
                  << " global photons\n";
        for (const photon::photon_t& p : result.caustic.photons) {
            std::cout << "the first caustic photon: " << p << '\n';
            break;
        }
    } catch (const photon::parse_error& e) {
        std::cerr << e.what() << '\n';
        return 2;
    }
    return 0;
}
