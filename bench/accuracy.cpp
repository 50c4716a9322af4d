// photon-accuracy: the cost/error trade of docs/accuracy.md, measured. Writes three CSV files and
// prints their tables (markdown); bench/plot_accuracy.py turns the CSVs into docs/images/accuracy.png.
//   photon-accuracy [--out DIR] [--reference 10000000] [--quick]
// Every option is checked before any work (exit 2 on a bad one, with the option named); each table
// is its own function.
// 1. intersection.csv: float and double, naive and robust sphere quadratic: ns per ray against the
//    fraction of rays whose closest surface differs from the exact answer, and the median relative
//    error of the hit distance. Exact answers: the same closest-hit computed in __float128 (113-bit
//    significand; every product of two doubles is exact in it) from the double-precision scene and
//    rays, with a Newton-refined square root. Two ray sets: the rays the airball spec run casts, and
//    grazing rays aimed within 1e-13..1e-4 (relative) of a sphere's silhouette from 10 to 10^4 units.
// 2. rng.csv: spec_rand (glibc) against pcg32, sequential and keyed: ns per uniform(), ns per photon
//    stream (open + 2 draws), and the chi-square p-value of 10^7 (u1, u2) pairs in 64 x 64 cells,
//    summed over 5 seeds (one p-value for 5 x 10^7 pairs).
// 3. density.csv: caustic photons stored against the relative L2 error of the caustic's density on
//    the airball floor (5 x 8 units under the glass sphere, 0.1-unit cells), against a 10^7-photon
//    reference run with another seed; spec bundle, keyed, all threads.
#include "bench_support.hpp"

#include <photon/stats/chi_square.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

#if defined(__SIZEOF_FLOAT128__)
__extension__ typedef __float128 quad; // 113-bit significand (software arithmetic in GCC and Clang)
constexpr const char* quad_name = "__float128";
#else
typedef long double quad; // where __float128 is missing: x87's 64-bit significand, or double
constexpr const char* quad_name = "long double";
#endif

quad quad_sqrt(quad v) {
    if (!(v > 0)) return 0;
    quad x = static_cast<quad>(std::sqrt(static_cast<long double>(v)));
    x = (x + v / x) / 2; // Newton: 64 -> 113 bits
    x = (x + v / x) / 2;
    return x;
}

struct qvec {
    quad x, y, z;
    explicit qvec(const photon::dvec3& v) : x(v.x), y(v.y), z(v.z) {}
    qvec(quad a, quad b, quad c) : x(a), y(b), z(c) {}
};
quad dot(const qvec& a, const qvec& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
qvec operator-(const qvec& a, const qvec& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }

struct exact_hit {
    int surface = -1;
    quad t = 0;
};

/// The exact closest hit (t > 0) of a double ray in the double scene, in quad precision.
exact_hit exact_closest(const bench::scene_t& scene, const photon::ray_t& ray) {
    const qvec o(ray.origin()), d(ray.direction());
    exact_hit best;
    const auto consider = [&](quad t, std::uint32_t surface) {
        if (t > 0 && (best.surface < 0 || t < best.t)) best = {int(surface), t};
    };
    scene.for_each_object([&](const auto& shape, std::uint32_t surface) {
        using S = std::decay_t<decltype(shape)>;
        if constexpr (std::is_same_v<S, photon::sphere>) {
            const qvec f = o - qvec(shape.center);
            const quad a = dot(d, d), b = dot(f, d), r = shape.radius;
            const quad disc = b * b - a * (dot(f, f) - r * r);
            if (disc < 0) return;
            const quad root = quad_sqrt(disc);
            const quad t0 = (-b - root) / a, t1 = (-b + root) / a;
            consider(t0 > 0 ? t0 : t1, surface);
        } else {
            const qvec n(shape.normal);
            const quad den = dot(n, d);
            if (den == 0) return;
            consider((quad(shape.distance) - dot(n, o)) / den, surface);
        }
    });
    return best;
}

template <class T, class Algorithm>
using scene_of = photon::scene<photon::basic_sphere<T, Algorithm>, photon::basic_plane<T>>;

/// The double scene rounded to T; `original[i]` is the double scene's surface of surface i.
template <class T, class Algorithm>
scene_of<T, Algorithm> convert(const bench::scene_t& scene, std::vector<int>& original) {
    scene_of<T, Algorithm> out;
    for (const auto& m : scene.materials()) out.add_material(m);
    original.clear();
    scene.for_each_object([&](const auto& shape, std::uint32_t surface) {
        using S = std::decay_t<decltype(shape)>;
        const std::uint32_t material = scene.surfaces()[surface].material;
        if constexpr (std::is_same_v<S, photon::sphere>)
            out.add(photon::basic_sphere<T, Algorithm>{photon::vec3<T>(shape.center), T(shape.radius)}, material);
        else
            out.add(photon::basic_plane<T>{photon::vec3<T>(shape.normal), T(shape.distance)}, material);
        original.push_back(int(surface));
    });
    return out;
}

struct intersection_row {
    std::string variant, rays;
    double ns_per_ray, wrong_surface, median_relative_t_error;
};

template <class T, class Algorithm>
intersection_row measure_intersection(const std::string& name, const std::string& set, const bench::scene_t& scene,
                                      const std::vector<photon::ray_t>& rays, const std::vector<exact_hit>& exact) {
    std::vector<int> original;
    const auto s = convert<T, Algorithm>(scene, original);
    std::vector<photon::basic_ray<T>> converted;
    converted.reserve(rays.size());
    for (const auto& r : rays) converted.emplace_back(photon::vec3<T>(r.origin()), photon::vec3<T>(r.direction()));
    std::size_t wrong = 0;
    std::vector<double> errors;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const auto h = s.closest_hit(converted[i]);
        const int surface = h ? original[h->surface] : -1;
        if (surface != exact[i].surface) {
            ++wrong;
        } else if (h) {
            errors.push_back(std::abs(double((quad(h->t) - exact[i].t) / exact[i].t)));
        }
    }
    std::sort(errors.begin(), errors.end());
    const auto timing = bench::time_interleaved(5, {[&] {
        double sum = 0;
        for (const auto& r : converted)
            if (const auto h = s.closest_hit(r)) sum += double(h->t);
        bench::keep(sum);
    }})[0];
    return {name, set, 1e9 * timing.median() / double(rays.size()), double(wrong) / double(rays.size()),
            errors.empty() ? 0.0 : errors[errors.size() / 2]};
}

/// Rays aimed near a sphere's silhouette from far away: where the quadratic loses digits.
std::vector<photon::ray_t> grazing_rays(const bench::scene_t& scene, std::size_t n) {
    const auto spheres = scene.objects<photon::sphere>();
    photon::pcg32 rng(12345);
    std::vector<photon::ray_t> rays;
    rays.reserve(n);
    while (rays.size() < n) {
        const photon::sphere& s = spheres[rays.size() % spheres.size()];
        const double distance = std::pow(10.0, 1.0 + 3.0 * rng.uniform()); // 10 .. 10^4
        const photon::dvec3 from = s.center + distance * photon::uniform_sphere(rng);
        // Aim so that the line passes r (1 + delta) from the centre: sin(alpha) = r (1 + delta) / D.
        const photon::dvec3 axis = glm::normalize(s.center - from);
        const photon::frame f = photon::frame::around(axis);
        const double phi = 2.0 * std::numbers::pi * rng.uniform();
        const double delta = (rng.uniform() < 0.5 ? -1.0 : 1.0) * std::pow(10.0, -13.0 + 9.0 * rng.uniform());
        const double sin_alpha = s.radius * (1.0 + delta) / distance;
        const double cos_alpha = std::sqrt(1.0 - sin_alpha * sin_alpha);
        const photon::dvec3 across = std::cos(phi) * f.t + std::sin(phi) * f.b;
        const photon::dvec3 target = from + cos_alpha * axis + sin_alpha * across;
        rays.emplace_back(from, glm::normalize(target - from));
    }
    return rays;
}

struct rng_row {
    std::string generator, mode;
    double ns_per_uniform, ns_per_stream, chi_square, p_value;
    int dof;
};

/// Pearson's chi-square of n (u1, u2) pairs in 64 x 64 cells, summed over `seeds` independent runs
/// (seeds 1, 2, ...): the sum of independent chi-squares is a chi-square with the summed degrees of
/// freedom, so one p-value speaks for all runs and a lucky or unlucky seed weighs less.
template <class Rng>
photon::stats::chi_square_result pairs_chi_square(bool keyed, std::size_t n, int seeds) {
    constexpr int side = 64;
    const auto cell = [](double u) { return std::min(side - 1, int(u * side)); };
    std::vector<photon::stats::chi_square_result> runs;
    for (int seed = 1; seed <= seeds; ++seed) {
        std::vector<double> observed(side * side, 0.0), expected(side * side, double(n) / (side * side));
        Rng sequential(static_cast<std::uint64_t>(seed));
        for (std::size_t i = 0; i < n; ++i) {
            double u1, u2;
            if (keyed) {
                Rng r = Rng::keyed(static_cast<std::uint64_t>(seed), 0, i);
                u1 = r.uniform();
                u2 = r.uniform();
            } else {
                u1 = sequential.uniform();
                u2 = sequential.uniform();
            }
            observed[std::size_t(cell(u1) * side + cell(u2))] += 1.0;
        }
        runs.push_back(photon::stats::pearson_chi_square(observed, expected));
    }
    return photon::stats::combined(runs);
}

template <class Rng>
std::vector<rng_row> measure_rng(const std::string& name, std::size_t n) {
    Rng r(1);
    const std::size_t draws = 10 * n;
    const auto uniform_time = bench::time_interleaved(3, {[&] {
        double sum = 0;
        for (std::size_t i = 0; i < draws; ++i) sum += r.uniform();
        bench::keep(sum);
    }})[0];
    const auto stream_time = bench::time_interleaved(3, {[&] {
        double sum = 0;
        for (std::size_t i = 0; i < n; ++i) {
            Rng k = Rng::keyed(1, 0, i);
            sum += k.uniform() + k.uniform();
        }
        bench::keep(sum);
    }})[0];
    const double per_uniform = 1e9 * uniform_time.median() / double(draws);
    const int seeds = n >= 10'000'000 ? 5 : 2;
    const auto seq = pairs_chi_square<Rng>(false, n, seeds);
    const auto key = pairs_chi_square<Rng>(true, n, seeds);
    return {{name, "sequential", per_uniform, 2 * per_uniform, seq.statistic, seq.p_value, seq.dof},
            {name, "keyed", per_uniform, 1e9 * stream_time.median() / double(n), key.statistic, key.p_value, key.dof}};
}

/// Fractions of caustic photons per 0.1-unit floor cell, x in [1.5, 6.5], z in [-6.5, 1.5].
struct floor_grid {
    static constexpr int nx = 50, nz = 80;
    static constexpr double x0 = 1.5, z0 = -6.5, cell = 0.1;
    std::vector<double> fraction = std::vector<double>(nx * nz, 0.0);

    template <class Storage>
    floor_grid(const bench::scene_t& scene, const Storage& photons) {
        std::uint32_t floor = 0;
        for (std::uint32_t i = 0; i < scene.surfaces().size(); ++i)
            if (scene.surfaces()[i].name == "floor") floor = i;
        for (const auto& p : photons) {
            if (p.surface() != floor) continue;
            const int i = int(std::floor((p.position().x - x0) / cell));
            const int k = int(std::floor((p.position().z - z0) / cell));
            if (i >= 0 && i < nx && k >= 0 && k < nz) fraction[std::size_t(k * nx + i)] += 1.0;
        }
        for (double& f : fraction) f /= double(photons.size());
    }
    /// ||this - reference|| / ||reference|| over the cells.
    [[nodiscard]] double relative_l2(const floor_grid& reference) const {
        double num = 0, den = 0;
        for (std::size_t i = 0; i < fraction.size(); ++i) {
            num += (fraction[i] - reference.fraction[i]) * (fraction[i] - reference.fraction[i]);
            den += reference.fraction[i] * reference.fraction[i];
        }
        return std::sqrt(num / den);
    }
};

/// The options, each checked before any work (exit 2 on a bad one).
struct settings {
    std::filesystem::path out = "accuracy-results";
    std::size_t reference_photons = 10'000'000;
    bool quick = false;
};

settings parse(int argc, char** argv) {
    settings s;
    for (bench::arguments args(argc, argv, "photon-accuracy",
                               "photon-accuracy [--out DIR] [--reference 10000..100000000] [--quick]");
         args.next();) {
        if (args.is("--out")) s.out = args.folder();
        else if (args.is("--reference")) s.reference_photons = std::size_t(args.whole(10'000, 100'000'000));
        else if (args.is("--quick")) s.quick = true;
        else args.unknown();
    }
    if (s.quick) s.reference_photons = std::min<std::size_t>(s.reference_photons, 300'000);
    return s;
}

/// 1. intersection.csv: each sphere algorithm in float and double against the exact closest hit.
void intersection_table(const bench::scene_t& scene, const std::filesystem::path& out, bool quick) {
    std::vector<photon::ray_t> recorded;
    {
        const bench::recording_scene recorder{&scene, &recorded};
        photon::photon_tracer<bench::recording_scene> tracer(recorder, {.seed = 1});
        (void)tracer.shoot({quick ? 20'000u : 100'000u, quick ? 20'000u : 100'000u});
    }
    const std::vector<std::pair<std::string, std::vector<photon::ray_t>>> sets = {
        {"airball spec run", recorded}, {"grazing", grazing_rays(scene, quick ? 50'000 : 300'000)}};
    std::vector<intersection_row> rows;
    for (const auto& [set, rays] : sets) {
        std::vector<exact_hit> exact;
        exact.reserve(rays.size());
        for (const auto& r : rays) exact.push_back(exact_closest(scene, r));
        rows.push_back(measure_intersection<float, photon::naive_quadratic>("float naive", set, scene, rays, exact));
        rows.push_back(measure_intersection<float, photon::robust_quadratic>("float robust", set, scene, rays, exact));
        rows.push_back(measure_intersection<double, photon::naive_quadratic>("double naive", set, scene, rays, exact));
        rows.push_back(
            measure_intersection<double, photon::robust_quadratic>("double robust (default)", set, scene, rays, exact));
        std::printf("%s: %zu rays, exact answers in %s\n", set.c_str(), rays.size(), quad_name);
    }
    {
        std::ofstream csv(out / "intersection.csv");
        csv << "variant,rays,ns_per_ray,wrong_surface,median_relative_t_error\n";
        std::printf("\n| intersection | rays | ns per ray | closest surface wrong | median relative error of t |\n"
                    "|---|---|---:|---:|---:|\n");
        for (const auto& r : rows) {
            csv << r.variant << ',' << r.rays << ',' << r.ns_per_ray << ',' << r.wrong_surface << ','
                << r.median_relative_t_error << '\n';
            std::printf("| %s | %s | %.1f | %.2e | %.1e |\n", r.variant.c_str(), r.rays.c_str(), r.ns_per_ray,
                        r.wrong_surface, r.median_relative_t_error);
        }
    }

}

/// 2. rng.csv: spec_rand against pcg32, sequential and keyed.
void rng_table(const std::filesystem::path& out, bool quick) {
    const std::size_t pairs = quick ? 1'000'000 : 10'000'000;
    std::vector<rng_row> rng_rows = measure_rng<photon::spec_rand>("spec_rand (glibc)", pairs);
    for (auto& r : measure_rng<photon::pcg32>("pcg32", pairs)) rng_rows.push_back(r);
    {
        std::ofstream csv(out / "rng.csv");
        csv << "generator,mode,ns_per_uniform,ns_per_stream,chi_square,dof,p_value\n";
        std::printf("\n| generator | streams | ns per uniform() | ns per photon stream (open + 2 draws) | "
                    "chi-square (dof), %zu pairs in 64x64 cells, summed over %d seeds | p-value |\n"
                    "|---|---|---:|---:|---:|---:|\n",
                    pairs, pairs >= 10'000'000 ? 5 : 2);
        for (const auto& r : rng_rows) {
            csv << r.generator << ',' << r.mode << ',' << r.ns_per_uniform << ',' << r.ns_per_stream << ','
                << r.chi_square << ',' << r.dof << ',' << r.p_value << '\n';
            std::printf("| %s | %s | %.2f | %.1f | %.0f (%d) | %.3f |\n", r.generator.c_str(), r.mode.c_str(),
                        r.ns_per_uniform, r.ns_per_stream, r.chi_square, r.dof, r.p_value);
        }
    }

}

/// 3. density.csv: caustic photons stored against the caustic density's error.
void density_table(const bench::scene_t& scene, const std::filesystem::path& out, std::size_t reference_photons) {
    using tracer_t = photon::photon_tracer<bench::scene_t>;
    const unsigned threads = photon::hardware_threads();
    double reference_seconds = 0;
    const floor_grid reference = [&] {
        tracer_t tracer(scene, {.seed = 1, .threads = threads, .streams = photon::stream_mode::keyed});
        photon::pass_result<photon::pointer_storage> r;
        reference_seconds = bench::seconds([&] { r = tracer.shoot_caustic(reference_photons); });
        return floor_grid(scene, r.photons);
    }();
    std::ofstream csv(out / "density.csv");
    csv << "photons,seconds,relative_l2_error,error_against_truth\n";
    std::printf("\n| caustic photons | seconds (%u threads) | relative L2 error against the reference | "
                "estimated error against the truth |\n|---:|---:|---:|---:|\n",
                threads);
    for (const std::size_t n : {1'000u, 3'000u, 10'000u, 30'000u, 100'000u, 300'000u, 1'000'000u, 3'000'000u}) {
        if (n * 3 > reference_photons) break;
        tracer_t tracer(scene, {.seed = 2, .threads = threads, .streams = photon::stream_mode::keyed});
        photon::pass_result<photon::pointer_storage> r;
        const double s = bench::seconds([&] { r = tracer.shoot_caustic(n); });
        const double error = floor_grid(scene, r.photons).relative_l2(reference);
        // Both runs are noisy: error^2 = c^2 / n + c^2 / n_ref for a histogram; take the n part.
        const double truth = error / std::sqrt(1.0 + double(n) / double(reference_photons));
        csv << n << ',' << s << ',' << error << ',' << truth << '\n';
        std::printf("| %zu | %.3f | %.3f | %.3f |\n", n, s, error, truth);
    }
    std::printf("| %zu (reference, seed 1) | %.1f | 0 | |\n", reference_photons, reference_seconds);
}

} // namespace

int main(int argc, char** argv) {
    const settings how = parse(argc, argv);
    const bench::scene_t scene = bench::load_scene_or_exit("photon-accuracy", PHOTON_SCENES_DIR "/airball.txt");
    std::filesystem::create_directories(how.out);
    intersection_table(scene, how.out, how.quick);
    rng_table(how.out, how.quick);
    density_table(scene, how.out, how.reference_photons);
    return 0;
}
