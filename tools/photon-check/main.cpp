// photon-check SCENE --caustic FILE --global FILE [--seed S]: judges photon files (`x y z` a
// line) written by any implementation of the assignment against the library's own spec run, and
// prints a readable report ending in PASS or FAIL (with reasons, and the likely cause where the
// failure has the signature of a known mistake).
// Exit status: 0 pass, 1 fail, 2 bad input (an unreadable or malformed scene or photon file,
// named by FILE:LINE:COLUMN, or a bad argument).
#include "check.hpp"

#include <photon/io/photon_file.hpp>
#include <photon/scene/parser.hpp>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <string>

int main(int argc, char** argv) {
    std::string scene_path, caustic_path, global_path;
    photon::check::check_options options;
    bool lenient = false;
    bool quiet = false;
    CLI::App app{"Judges caustic and global photon files against a scene: every photon must lie on a surface, "
                 "and the distributions must match the library's own spec run (two-sample tests)."};
    app.add_option("scene", scene_path, "scene file (e.g. scenes/airball.txt)")->required();
    app.add_option("--caustic", caustic_path, "caustic photon file, one 'x y z' a line")->required();
    app.add_option("--global", global_path, "global photon file, one 'x y z' a line")->required();
    app.add_option("--seed", options.seed, "seed of the reference spec run")->capture_default_str();
    app.add_option("--reference", options.reference_size,
                   "reference photons of each kind (at least the file's count)")->capture_default_str();
    app.add_option("--alpha", options.alpha, "family-wise significance level of the tests")
        ->check(CLI::Range(1e-12, 0.5))
        ->capture_default_str();
    app.add_option("--max-bounce", options.max_bounce, "the reference run's bounce limit")
        ->check(CLI::Range(0, 1000))
        ->capture_default_str();
    app.add_flag("--lenient", lenient, "skip unknown words in the scene with a warning");
    app.add_flag("--quiet", quiet, "print only the verdict and its reasons");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int status = app.exit(e);
        return status == 0 ? 0 : 2;
    }
    try {
        const auto description = photon::read_scene_file(scene_path, {.lenient = lenient});
        for (const auto& w : description.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
        const auto caustic = photon::read_positions(caustic_path);
        const auto global = photon::read_positions(global_path);
        options.caustic_label = caustic_path;
        options.global_label = global_path;
        const auto report = photon::check::check_photons(description, caustic, global, options);
        if (quiet) {
            const auto at = report.text.rfind(report.pass ? "PASS" : "FAIL");
            std::fputs(report.text.c_str() + (at == std::string::npos ? 0 : at), stdout);
        } else {
            std::fputs(report.text.c_str(), stdout);
        }
        return report.pass ? 0 : 1;
    } catch (const photon::parse_error& e) {
        std::fprintf(stderr, "photon-check: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "photon-check: %s\n", e.what());
        return 2;
    }
}
