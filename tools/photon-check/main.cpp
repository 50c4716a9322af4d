// photon-check SCENE --caustic FILE --global FILE [--seed S] [--json]: judges photon files (`x y z`
// a line) written by any implementation of the assignment against the library's own spec run, and
// prints a readable report ending in PASS or FAIL (with reasons, and the likely cause where the
// failure has the signature of a known mistake), or the same result as JSON.
// Exit status: 0 pass, 1 fail, 2 bad input (a bad argument, an unreadable or malformed scene or
// photon file, named by FILE:LINE:COLUMN), found before any photon is traced.
#include "check.hpp"
#include "report.hpp"

#include <photon/io/photon_file.hpp>
#include <photon/scene/parser.hpp>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

namespace {

/// A whole number from 0 to 2^64 - 1, written in decimal digits only (so "-1" cannot wrap).
const CLI::Validator whole_64(
    [](std::string& text) -> std::string {
        const std::string largest = "18446744073709551615";
        const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
        if (!digits || text.size() > largest.size() || (text.size() == largest.size() && text > largest))
            return "expected a whole number from 0 to " + largest + ", got '" + text + "'";
        return {};
    },
    "0..2^64-1");

/// A whole number (decimal digits only) in [lo, hi].
CLI::Validator whole_in(unsigned long long lo, unsigned long long hi, const std::string& bounds) {
    return CLI::Validator(
        [=](std::string& text) -> std::string {
            const bool digits = !text.empty() && text.size() <= 18 && text.find_first_not_of("0123456789") == std::string::npos;
            const unsigned long long x = digits ? std::strtoull(text.c_str(), nullptr, 10) : 0;
            return digits && x >= lo && x <= hi ? std::string()
                                                : "expected a whole number in " + bounds + ", got '" + text + "'";
        },
        bounds);
}

/// A number in (lo, hi], with the bounds in the message as written.
CLI::Validator number_in(double lo, double hi, const std::string& bounds) {
    return CLI::Validator(
        [=](std::string& text) -> std::string {
            char* end = nullptr;
            const double x = std::strtod(text.c_str(), &end);
            const bool ok = !text.empty() && *end == '\0' && x > lo && x <= hi;
            return ok ? std::string() : "expected a number in " + bounds + ", got '" + text + "'";
        },
        bounds);
}

} // namespace

int main(int argc, char** argv) {
    std::string scene_path, caustic_path, global_path;
    photon::check::check_options options;
    bool lenient = false, quiet = false, json = false;
    CLI::App app{"Judges caustic and global photon files against a scene: every photon must lie on a surface, "
                 "and the distributions must match the library's own spec run (two-sample tests)."};
    app.add_option("scene", scene_path, "scene file (e.g. scenes/airball.txt)")->required()->check(CLI::ExistingFile);
    app.add_option("--caustic", caustic_path, "caustic photon file, one 'x y z' a line")
        ->required()
        ->check(CLI::ExistingFile);
    app.add_option("--global", global_path, "global photon file, one 'x y z' a line")->required()->check(CLI::ExistingFile);
    // Checked as text: CLI11 alone would read "-1" into an unsigned seed as 2^64 - 1.
    app.add_option("--seed", options.seed, "seed of the reference spec run (0 to 2^64 - 1)")
        ->check(whole_64)
        ->capture_default_str();
    app.add_option("--reference", options.reference_size,
                   "reference photons of each kind (at least the file's count; 1 to 10^8)")
        ->check(whole_in(1, 100'000'000, "[1, 10^8]"))
        ->capture_default_str();
    app.add_option("--alpha", options.alpha, "family-wise significance level of the tests")
        ->check(number_in(0.0, 0.5, "(0, 0.5]"))
        ->capture_default_str();
    app.add_option("--max-bounce", options.max_bounce, "the reference run's bounce limit")
        ->check(whole_in(0, 1000, "[0, 1000]"))
        ->capture_default_str();
    app.add_flag("--lenient", lenient, "skip unknown words in the scene with a warning");
    auto* quiet_flag = app.add_flag("--quiet", quiet, "print only the verdict and its reasons");
    app.add_flag("--json", json, "print the result as one JSON object (for scripts)")->excludes(quiet_flag);
    try {
        app.parse(argc, argv);
        if (const std::string bad = photon::check::invalid_option(options); !bad.empty())
            throw CLI::ValidationError(bad);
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
        const auto result = photon::check::check_photons(description, caustic, global, options);
        const std::string report = json ? photon::check::json_report(result) : photon::check::text_report(result, quiet);
        std::fputs(report.c_str(), stdout);
        return result.pass ? 0 : 1;
    } catch (const std::exception& e) {
        // parse_error (a scene or photon file, FILE:LINE:COLUMN) and I/O errors alike: bad input.
        std::fprintf(stderr, "photon-check: %s\n", e.what());
        return 2;
    }
}
