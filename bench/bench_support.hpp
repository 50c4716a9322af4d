#pragma once
// Shared by the benchmark programs: their command lines read strictly (every value checked before
// any work, exit 2 on a bad one), timing with repeats (median and spread), the airball scene, a
// scene wrapper that records every ray the tracer casts, and the bare closest-hit loop over the
// same primitives (the limit the library's closest_hit is compared with).
#include <photon/io/output_folder.hpp>
#include <photon/photon.hpp>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace bench {

using scene_t = photon::scene<photon::sphere, photon::plane>;
using clock = std::chrono::steady_clock;

/// Seconds taken by f().
template <class F>
double seconds(F&& f) {
    const auto start = clock::now();
    f();
    return std::chrono::duration<double>(clock::now() - start).count();
}

/// Repeated timings of one thing.
struct timing {
    std::vector<double> runs; ///< seconds, sorted
    double cpu = 0;           ///< median processor seconds, all threads (std::clock)
    [[nodiscard]] double median() const { return runs[runs.size() / 2]; }
    [[nodiscard]] double best() const { return runs.front(); }
    [[nodiscard]] double worst() const { return runs.back(); }
    /// (worst - best) / median, in percent.
    [[nodiscard]] double spread_percent() const { return 100.0 * (worst() - best()) / median(); }
};

/// Keeps a value alive so the optimiser cannot drop the work that made it.
template <class T>
inline void keep(const T& value) {
    asm volatile("" : : "g"(&value) : "memory");
}

/// Times several things in turns (one run of each, then again): a change of load on a shared
/// machine then falls on all of them alike instead of on whichever ran during it. The one timing
/// routine of the benchmarks: one thing alone is `time_interleaved(repeats, {job})[0]`.
inline std::vector<timing> time_interleaved(int repeats, const std::vector<std::function<void()>>& jobs) {
    std::vector<timing> out(jobs.size());
    std::vector<std::vector<double>> cpu(jobs.size());
    for (int i = 0; i < repeats; ++i)
        for (std::size_t j = 0; j < jobs.size(); ++j) {
            const std::clock_t c0 = std::clock();
            out[j].runs.push_back(seconds(jobs[j]));
            cpu[j].push_back(double(std::clock() - c0) / CLOCKS_PER_SEC);
        }
    for (std::size_t j = 0; j < jobs.size(); ++j) {
        std::sort(out[j].runs.begin(), out[j].runs.end());
        std::sort(cpu[j].begin(), cpu[j].end());
        out[j].cpu = cpu[j][cpu[j].size() / 2];
    }
    return out;
}

inline scene_t load_scene(const std::string& path) {
    return photon::make_scene<scene_t>(photon::read_scene_file(path));
}

/// A benchmark's command line, read strictly before any work: an unknown option, a missing value
/// or a value out of its range prints what was expected and exits 2; `--help` prints the usage
/// and exits 0.
///   for (bench::arguments args(argc, argv, "photon-bench", usage); args.next();)
///       if (args.is("--repeats")) s.repeats = int(args.whole(1, 1000));
///       else args.unknown();
class arguments {
public:
    arguments(int argc, char** argv, std::string program, std::string usage)
        : argc_(argc), argv_(argv), program_(std::move(program)), usage_(std::move(usage)) {}

    /// Moves to the next option; false after the last.
    bool next() {
        current_ = ++i_;
        return i_ < argc_;
    }
    /// The current option is `name`.
    [[nodiscard]] bool is(const char* name) const { return option() == name; }
    /// The value after the current option.
    std::string value() {
        if (i_ + 1 >= argc_) fail("needs a value");
        return argv_[++i_];
    }
    /// The value after the current option as a whole decimal number in [least, most].
    std::uint64_t whole(std::uint64_t least, std::uint64_t most) {
        const std::string text = value();
        std::uint64_t v = 0;
        const char* const end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, v);
        const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
        if (!digits || ec != std::errc{} || ptr != end || v < least || v > most)
            fail("expected a whole number from " + std::to_string(least) + " to " +
                 std::to_string(most) + ", got '" + text + "'");
        return v;
    }
    /// The value after the current option as a folder that can be made and written in.
    std::string folder() {
        std::string dir = value();
        if (const auto problem = photon::output_folder_problem(dir)) fail(*problem);
        return dir;
    }
    /// The current option is none of the program's: usage, and exit 0 for --help, 2 otherwise.
    [[noreturn]] void unknown() const {
        const bool help = is("--help") || is("-h");
        if (!help) std::fprintf(stderr, "%s: unknown option '%s'\n", program_.c_str(), option().c_str());
        std::fprintf(help ? stdout : stderr, "usage: %s\n", usage_.c_str());
        std::exit(help ? 0 : 2);
    }
    /// Prints `program: option: message` and exits 2.
    [[noreturn]] void fail(const std::string& message) const {
        std::fprintf(stderr, "%s: %s: %s\n", program_.c_str(), option().c_str(), message.c_str());
        std::exit(2);
    }

private:
    [[nodiscard]] std::string option() const { return argv_[current_]; }
    int argc_;
    char** argv_;
    int i_ = 0;       ///< the last argument read
    int current_ = 0; ///< the option being read
    std::string program_, usage_;
};

/// The scene of a benchmark, read before any work; a bad scene prints its error and exits 2.
inline scene_t load_scene_or_exit(const char* program, const std::string& path) {
    try {
        return load_scene(path);
    } catch (const photon::parse_error& e) {
        std::fprintf(stderr, "%s: %s\n", program, e.what());
        std::exit(2);
    }
}

/// A traceable scene that forwards to another and appends every ray cast to `rays`.
struct recording_scene {
    using hit_type = scene_t::hit_type;
    const scene_t* scene;
    std::vector<photon::ray_t>* rays;

    [[nodiscard]] std::optional<hit_type> closest_hit(const photon::ray_t& r) const {
        rays->push_back(r);
        return scene->closest_hit(r);
    }
    [[nodiscard]] const photon::material& material_at(const hit_type& h) const noexcept {
        return scene->material_at(h);
    }
    [[nodiscard]] const std::vector<photon::light>& lights() const noexcept { return scene->lights(); }
    [[nodiscard]] bool has_transmissive() const noexcept { return scene->has_transmissive(); }
};

/// The closest hit over a scene's spheres and planes written as one plain loop: the same robust
/// quadratic and plane test as the library's shapes, but the point and normal are computed once,
/// for the winner only, and nothing is wrapped in std::optional. This is the limit.
class bare_scene {
public:
    struct result {
        double t;
        photon::dvec3 point, normal;
        int surface; ///< -1: no hit
    };

    explicit bare_scene(const scene_t& s) {
        s.for_each_object([&](const auto& shape, std::uint32_t surface) {
            using S = std::decay_t<decltype(shape)>;
            if constexpr (std::is_same_v<S, photon::sphere>)
                spheres_.push_back({shape.center, shape.radius * shape.radius, shape.radius, int(surface)});
            else
                planes_.push_back({shape.normal, shape.distance, int(surface)});
        });
    }

    [[nodiscard]] result closest_hit(const photon::ray_t& ray) const noexcept {
        const photon::dvec3& o = ray.origin();
        const photon::dvec3& d = ray.direction();
        const double a = glm::dot(d, d);
        double best = std::numeric_limits<double>::infinity();
        int which = -1;
        bool sphere_hit = false;
        for (int i = 0; i < int(spheres_.size()); ++i) {
            const sphere& s = spheres_[std::size_t(i)];
            const photon::dvec3 f = o - s.center;
            const double b = glm::dot(f, d);
            const photon::dvec3 l = f - (b / a) * d;
            const double disc = a * (s.r2 - glm::dot(l, l));
            if (!(disc >= 0.0)) continue;
            const double c = glm::dot(f, f) - s.r2;
            const double q = -(b + std::copysign(std::sqrt(disc), b));
            double t0 = c / q, t1 = q / a;
            if (t0 > t1) std::swap(t0, t1);
            const double t = t0 > 0.0 ? t0 : t1;
            if (t > 0.0 && t < best) {
                best = t;
                which = i;
                sphere_hit = true;
            }
        }
        for (int i = 0; i < int(planes_.size()); ++i) {
            const plane& p = planes_[std::size_t(i)];
            const double den = glm::dot(p.normal, d);
            const double t = (p.distance - glm::dot(p.normal, o)) / den;
            if (t > 0.0 && t < best) {
                best = t;
                which = i;
                sphere_hit = false;
            }
        }
        if (which < 0) return {best, {}, {}, -1};
        photon::dvec3 point = o + best * d;
        if (sphere_hit) {
            const sphere& s = spheres_[std::size_t(which)];
            const photon::dvec3 n = (point - s.center) / glm::length(point - s.center);
            return {best, s.center + s.radius * n, n, s.surface};
        }
        const plane& p = planes_[std::size_t(which)];
        point -= (glm::dot(p.normal, point) - p.distance) * p.normal;
        return {best, point, p.normal, p.surface};
    }

private:
    struct sphere {
        photon::dvec3 center;
        double r2, radius;
        int surface;
    };
    struct plane {
        photon::dvec3 normal;
        double distance;
        int surface;
    };
    std::vector<sphere> spheres_;
    std::vector<plane> planes_;
};

} // namespace bench
