// map-bench: photon's kd-tree against Jensen's heap-ordered balanced tree, nanoflann 1.4 and brute
// force, side by side in one run, and the radiance estimate's bias and variance.
//   map-bench [--repeats 3] [--sizes 250000,1000000] [--table trees|estimate|all] [--quick] [--uniform]
// Points: the positions of airball's global photons from today's physical tracer
// (photon_tracer<scene, physical_bundle>, seed 1); queries: the positions of another run's global
// photons (seed 2), so they lie where estimates are made. The Jensen pass's global map will
// replace these points when it lands. Each line: the fastest and the median of the repeats, the
// spread ((slowest - fastest) / median) and "cpu", the median processor time of all threads
// (std::clock); the methods of one table run in turns (time_interleaved), so a change of load on
// the shared machine falls on all of them alike. Ratios use the fastest repeats.
// Every method's k-th distance is compared with photon's for every query (they must agree
// exactly: the same arithmetic on the same doubles).
// The estimate table: the relative error of the irradiance estimate on the plane z = 0 lit by a
// point light at height 1 (tests/map/estimate_test.cpp's set-up), at 10^4..10^6 photons and
// k = 50..500, over a 10 x 10 grid of points and 8 independent photon sets.
#include "bench_support.hpp"

#include <photon/map/kd_tree.hpp>
#include <photon/map/radiance_estimate.hpp>

#include <nanoflann.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <numbers>
#include <string>
#include <system_error>
#include <vector>

namespace {

using photon::dvec3;
constexpr double inf = std::numeric_limits<double>::infinity();

struct settings {
    int repeats = 3;
    std::vector<std::size_t> sizes{250'000, 1'000'000};
    std::string table = "all";
    bool quick = false;
    bool uniform = false; ///< uniform points in the unit cube instead of airball's photons
};

[[noreturn]] void usage(int code) {
    std::fprintf(code ? stderr : stdout,
                 "usage: map-bench [--repeats N] [--sizes N,N,...] [--table trees|estimate|all] [--quick] [--uniform]\n");
    std::exit(code);
}

settings parse(int argc, char** argv) {
    settings s;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const auto value = [&]() -> std::string {
            if (i + 1 >= argc) usage(2);
            return argv[++i];
        };
        // A whole decimal number in [1, most], or the usage and exit 2 (no atoi: "3x" is not 3).
        const auto whole = [](const std::string& text, std::uint64_t most) -> std::uint64_t {
            std::uint64_t v = 0;
            const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
            if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos || ec != std::errc{} ||
                ptr != text.data() + text.size() || v < 1 || v > most)
                usage(2);
            return v;
        };
        if (a == "--repeats") {
            s.repeats = int(whole(value(), 1000));
        } else if (a == "--sizes") {
            s.sizes.clear();
            std::string list = value();
            for (std::size_t at = 0; at < list.size();) {
                const std::size_t comma = std::min(list.find(',', at), list.size());
                const std::size_t n = std::size_t(whole(list.substr(at, comma - at), 100'000'000));
                s.sizes.push_back(n);
                at = comma + 1;
            }
        } else if (a == "--table") {
            s.table = value();
            if (s.table != "trees" && s.table != "estimate" && s.table != "all") usage(2);
        } else if (a == "--quick") {
            s.quick = true;
        } else if (a == "--uniform") {
            s.uniform = true;
        } else {
            usage(a == "--help" || a == "-h" ? 0 : 2);
        }
    }
    return s;
}

void rule() { std::printf("%s\n", std::string(112, '-').c_str()); }

void row(const std::string& what, const bench::timing& t, const std::string& rate, const std::string& ratio) {
    std::printf("%-40s %9.1f ms %9.1f ms %6.1f%% %9.1f ms  %-14s %s\n", what.c_str(), 1e3 * t.best(),
                1e3 * t.median(), t.spread_percent(), 1e3 * t.cpu, rate.c_str(), ratio.c_str());
}

std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

// ---- Jensen's balanced kd-tree in heap order (Jensen 2001, "balance" and "locate_photons") -------
// Node i (1-based) holds one point, its children are 2i and 2i+1; each subtree is split at the
// median of its largest extent, placed so the tree is complete and left-balanced (no pointers).
class heap_tree {
public:
    explicit heap_tree(const std::vector<dvec3>& points) : nodes_(points.size() + 1) {
        std::vector<entry> work(points.size());
        for (std::size_t i = 0; i < points.size(); ++i) work[i] = {points[i], std::uint32_t(i), 0};
        if (!work.empty()) balance(work.data(), work.size(), 1);
    }
    [[nodiscard]] std::size_t memory_bytes() const { return nodes_.capacity() * sizeof(entry); }
    template <class Result>
    void find_neighbors(const dvec3& q, Result& r) const {
        if (nodes_.size() > 1) locate(1, q, r);
    }

private:
    struct entry {
        dvec3 p;
        std::uint32_t index;
        std::uint32_t axis;
    };
    // Points in the left subtree of a complete left-balanced tree of m nodes.
    static std::size_t left_size(std::size_t m) {
        if (m <= 1) return 0;
        std::size_t p = 1;
        while (p * 2 <= m) p *= 2; // largest power of two <= m
        return (p / 2 - 1) + std::min(m - p + 1, p / 2);
    }
    void balance(entry* first, std::size_t m, std::size_t at) {
        dvec3 lo(inf), hi(-inf);
        for (std::size_t i = 0; i < m; ++i) {
            lo = glm::min(lo, first[i].p);
            hi = glm::max(hi, first[i].p);
        }
        const dvec3 e = hi - lo;
        const std::uint32_t axis = e.x >= e.y && e.x >= e.z ? 0 : e.y >= e.z ? 1 : 2;
        const std::size_t l = left_size(m);
        std::nth_element(first, first + l, first + m,
                         [axis](const entry& a, const entry& b) { return a.p[int(axis)] < b.p[int(axis)]; });
        nodes_[at] = first[l];
        nodes_[at].axis = axis;
        if (l > 0) balance(first, l, 2 * at);
        if (m - l - 1 > 0) balance(first + l + 1, m - l - 1, 2 * at + 1);
    }
    template <class Result>
    void locate(std::size_t at, const dvec3& q, Result& r) const {
        const entry& e = nodes_[at];
        const std::size_t n = nodes_.size() - 1;
        if (2 * at <= n) {
            const double delta = q[int(e.axis)] - e.p[int(e.axis)];
            const std::size_t near_child = delta < 0 ? 2 * at : 2 * at + 1, far_child = delta < 0 ? 2 * at + 1 : 2 * at;
            if (near_child <= n) locate(near_child, q, r);
            if (far_child <= n && delta * delta <= r.bound()) locate(far_child, q, r);
        }
        const dvec3 d = e.p - q;
        const double d2 = d.x * d.x + d.y * d.y + d.z * d.z;
        if (d2 <= r.bound()) r.add(d2, e.index);
    }
    std::vector<entry> nodes_;
};

// ---- nanoflann over the same points (a contiguous array of dvec3: its best case) ----------------
// The accessor reads the doubles straight from the array (no GLM operator[] switch).
struct cloud {
    const double* xyz;
    std::size_t n;
    [[nodiscard]] std::size_t kdtree_get_point_count() const { return n; }
    [[nodiscard]] double kdtree_get_pt(std::uint32_t i, std::size_t dim) const { return xyz[3 * std::size_t(i) + dim]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const { return false; }
};
// photon's max-heap result set in nanoflann's result-set shape: nanoflann's tree with photon's
// k-nearest set, to tell the tree's share of a difference from the result set's (nanoflann's
// KNNResultSet keeps its k sorted by insertion, O(k) a candidate; a heap is O(log k)).
struct heap_for_nanoflann {
    photon::knn_result* r;
    [[nodiscard]] double worstDist() const { return r->bound(); }
    bool addPoint(double d2, std::uint32_t i) {
        r->add(d2, i);
        return true;
    }
    [[nodiscard]] bool full() const { return r->full(); }
};
using nanoflann_tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, cloud, double, std::uint32_t>,
                                                           cloud, 3, std::uint32_t>;

std::vector<dvec3> airball_global_positions(const bench::scene_t& scene, std::size_t n, std::uint64_t seed) {
    photon::photon_tracer<bench::scene_t, photon::physical_bundle> tracer(scene, {.seed = seed, .threads = 0});
    const auto pass = tracer.shoot_global(n);
    std::vector<dvec3> out;
    out.reserve(pass.photons.size());
    for (const photon::photon_t& p : pass.photons) out.push_back(p.position());
    return out;
}

void trees(const settings& how) {
    const bench::scene_t scene = bench::load_scene(PHOTON_SCENES_DIR "/airball.txt");
    for (const std::size_t n : how.sizes) {
        std::vector<dvec3> points, queries_all;
        if (how.uniform) {
            photon::pcg32 rng(1);
            const auto any = [&] { return dvec3(rng.uniform(), rng.uniform(), rng.uniform()); };
            for (std::size_t i = 0; i < n; ++i) points.push_back(any());
            for (std::size_t i = 0; i < 40'000; ++i) queries_all.push_back(any());
            std::printf("\n%zu points uniform in the unit cube (pcg32 seed 1); queries uniform too\n", points.size());
        } else {
            points = airball_global_positions(scene, n, 1);
            queries_all = airball_global_positions(scene, 40'000, 2);
            std::printf("\n%zu points (airball's global photons, physical tracer, seed 1); queries: global photons of seed 2\n",
                        points.size());
        }
        std::printf("%-40s %12s %12s %7s %12s  %-14s %s\n", "", "fastest", "median", "spread", "cpu", "rate", "ratio");
        rule();
        // Build.
        static_assert(sizeof(dvec3) == 3 * sizeof(double));
        const cloud c{&points[0].x, points.size()};
        std::size_t photon_bytes = 0, photon16_bytes = 0, photon64_bytes = 0, heap_bytes = 0, nano_bytes = 0;
        const auto built = bench::time_interleaved(how.repeats, {
            [&] { const photon::kd_tree t(points); photon_bytes = t.memory_bytes(); },
            [&] { const photon::kd_tree t(points, {.leaf_size = 16}); photon16_bytes = t.memory_bytes(); },
            [&] { const photon::kd_tree t(points, {.leaf_size = 64}); photon64_bytes = t.memory_bytes(); },
            [&] { const heap_tree t(points); heap_bytes = t.memory_bytes(); },
            [&] { nanoflann_tree t(3, c, nanoflann::KDTreeSingleIndexAdaptorParams(10)); nano_bytes = t.usedMemory(t); },
        });
        const double np = double(points.size());
        const auto per_photon = [&](std::size_t bytes) { return fmt("%.1f B/photon", double(bytes) / np); };
        std::printf("1. build (memory: what the index holds; nanoflann also needs the %zu-byte points kept alive)\n",
                    sizeof(dvec3));
        const char* names[] = {"photon kd_tree (leaf 32, the default)", "photon kd_tree (leaf 16)", "photon kd_tree (leaf 64)",
                               "Jensen heap-ordered tree", "nanoflann 1.4.3 (leaf 10)"};
        const std::size_t bytes[] = {photon_bytes, photon16_bytes, photon64_bytes, heap_bytes, nano_bytes};
        for (int i = 0; i < 5; ++i)
            row(names[i], built[std::size_t(i)], per_photon(bytes[i]),
                fmt("%.2fx nanoflann's time", built[std::size_t(i)].best() / built[4].best()) +
                    fmt(" (cpu %.2fx)", built[std::size_t(i)].cpu / built[4].cpu));

        const photon::kd_tree tree(points), tree16(points, {.leaf_size = 16}), tree64(points, {.leaf_size = 64});
        const heap_tree heap(points);
        const nanoflann_tree nano(3, c, nanoflann::KDTreeSingleIndexAdaptorParams(10));
        // The same points in photon's leaf order (neighbours in space are neighbours in memory):
        // what nanoflann gains when its dataset is laid out as photon's tree lays out its copy.
        std::vector<dvec3> sorted;
        sorted.reserve(points.size());
        for (const photon::kd_tree::entry& e : tree.entries()) sorted.push_back(e.position);
        const cloud sorted_cloud{&sorted[0].x, sorted.size()};
        const nanoflann_tree nano_sorted(3, sorted_cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
        for (const std::size_t k : {50, 100, 500}) {
            const std::size_t q = how.quick ? 2'000 : std::min<std::size_t>(queries_all.size(), 2'000'000 / k);
            const std::vector<dvec3> queries(queries_all.begin(), queries_all.begin() + std::ptrdiff_t(q));
            // Each method writes the k-th squared distance of every query into its own column;
            // after the timing every column must equal photon's (column 0).
            std::vector<std::vector<double>> kth(8, std::vector<double>(q));
            const auto photon_run = [&](const photon::kd_tree& t, unsigned threads, std::vector<double>& out) {
                photon::parallel_for(q, threads, 256, [&](std::size_t b, std::size_t e) {
                    photon::knn_result r(k); // one per chunk of 256 queries, none per query
                    for (std::size_t i = b; i < e; ++i) {
                        t.nearest(queries[i], k, inf, r);
                        out[i] = r.max_distance_squared();
                    }
                });
            };
            const auto timed = bench::time_interleaved(how.repeats, {
                [&] { photon_run(tree, 1, kth[0]); },
                [&] { photon_run(tree16, 1, kth[1]); },
                [&] { photon_run(tree64, 1, kth[2]); },
                [&] {
                    photon::knn_result r(k);
                    for (std::size_t i = 0; i < q; ++i) {
                        r.reset(k);
                        heap.find_neighbors(queries[i], r);
                        kth[3][i] = r.max_distance_squared();
                    }
                },
                [&] {
                    std::vector<std::uint32_t> idx(k);
                    std::vector<double> dist(k);
                    for (std::size_t i = 0; i < q; ++i) {
                        nanoflann::KNNResultSet<double, std::uint32_t, std::size_t> r(k);
                        r.init(idx.data(), dist.data());
                        nano.findNeighbors(r, &queries[i].x, nanoflann::SearchParams());
                        kth[4][i] = dist[r.size() - 1];
                    }
                },
                [&] { photon_run(tree, 2, kth[5]); },
                [&] {
                    photon::knn_result r(k);
                    for (std::size_t i = 0; i < q; ++i) {
                        r.reset(k);
                        heap_for_nanoflann h{&r};
                        nano.findNeighbors(h, &queries[i].x, nanoflann::SearchParams());
                        kth[6][i] = r.max_distance_squared();
                    }
                },
                [&] {
                    photon::knn_result r(k);
                    for (std::size_t i = 0; i < q; ++i) {
                        r.reset(k);
                        heap_for_nanoflann h{&r};
                        nano_sorted.findNeighbors(h, &queries[i].x, nanoflann::SearchParams());
                        kth[7][i] = r.max_distance_squared();
                    }
                },
            });
            std::size_t disagree[8] = {};
            for (std::size_t j = 1; j < 8; ++j)
                for (std::size_t i = 0; i < q; ++i) disagree[j] += kth[j][i] != kth[0][i];
            std::size_t disagree_brute = 0;
            const std::vector<double>& kth_photon = kth[0];
            // Brute force on a few queries: every distance, nth_element.
            const std::size_t qb = how.quick ? 5 : 20;
            std::vector<double> all(points.size());
            const auto brute = bench::time_interleaved(1, {[&] {
                for (std::size_t i = 0; i < qb; ++i) {
                    for (std::size_t j = 0; j < points.size(); ++j) {
                        const dvec3 d = points[j] - queries[i];
                        all[j] = d.x * d.x + d.y * d.y + d.z * d.z;
                    }
                    std::nth_element(all.begin(), all.begin() + std::ptrdiff_t(k - 1), all.end());
                    disagree_brute += all[k - 1] != kth_photon[i];
                }
            }})[0];
            const auto per_query = [&](const bench::timing& t, std::size_t count) {
                return fmt("%.2f", 1e6 * t.best() / double(count)) + fmt(" (%.2f)", 1e6 * t.cpu / double(count));
            };
            std::printf("2. k = %zu nearest, %zu queries, 1 thread unless said; rate: us/query wall (cpu)\n", k, q);
            const double nano_cpu = timed[4].cpu / double(q);
            const auto vs_nano = [&](const bench::timing& t, std::size_t count, std::size_t j) {
                return fmt("%.2fx nanoflann's cpu", t.cpu / double(count) / nano_cpu) + ", " +
                       std::to_string(disagree[j]) + " disagree";
            };
            row("photon kd_tree (leaf 32)", timed[0], per_query(timed[0], q), fmt("%.2fx nanoflann's cpu", timed[0].cpu / double(q) / nano_cpu));
            row("photon kd_tree (leaf 16)", timed[1], per_query(timed[1], q), vs_nano(timed[1], q, 1));
            row("photon kd_tree (leaf 64)", timed[2], per_query(timed[2], q), vs_nano(timed[2], q, 2));
            row("Jensen heap-ordered tree", timed[3], per_query(timed[3], q), vs_nano(timed[3], q, 3));
            row("nanoflann 1.4.3 (leaf 10)", timed[4], per_query(timed[4], q), "1 (reference), " + std::to_string(disagree[4]) + " disagree");
            row("nanoflann's tree, photon's max-heap", timed[6], per_query(timed[6], q), vs_nano(timed[6], q, 6));
            row("  the same over points in photon's order", timed[7], per_query(timed[7], q), vs_nano(timed[7], q, 7));
            row("photon kd_tree (leaf 32), 2 threads", timed[5], per_query(timed[5], q),
                fmt("%.2fx faster than 1 thread (wall)", timed[0].best() / timed[5].best()) +
                    fmt(", cpu %.2fx", timed[5].cpu / timed[0].cpu) + ", " + std::to_string(disagree[5]) + " disagree");
            row("brute force (" + std::to_string(qb) + " queries)", brute, per_query(brute, qb),
                fmt("%.0fx nanoflann's cpu", brute.cpu / double(qb) / nano_cpu) + ", " + std::to_string(disagree_brute) + " disagree");
        }
        rule();
    }
}

// ---- the estimate's bias and variance ------------------------------------------------------------
void estimate_table(const settings& how) {
    constexpr double pi = std::numbers::pi;
    const double h = 1.0, phi = 4 * pi, intensity = 1.0;
    const int realisations = how.quick ? 2 : 8;
    std::printf("\nirradiance estimate on z = 0 under a point light (I = 1 W/sr) at height 1: relative error over a 10 x 10 grid\n"
                "(|x|, |y| <= 1.35) and %d photon sets; bias = mean error, sd = standard deviation across sets (mean over\n"
                "points), rmse = root mean square error; 'derived' = the locally uniform k-NN values (tests/map/estimate_test.cpp)\n",
                realisations);
    std::printf("%10s %5s | %-28s | %-28s | %s\n", "photons", "k", "box: bias     sd    rmse", "cone 1.1: bias  sd   rmse",
                "simpson: bias  sd    rmse");
    rule();
    const std::size_t counts[] = {10'000, 100'000, 1'000'000};
    const std::size_t ks[] = {50, 100, 200, 500};
    for (const std::size_t emitted : counts) {
        if (how.quick && emitted > 100'000) continue;
        std::vector<photon::photon_map> maps;
        for (int s = 0; s < realisations; ++s) {
            photon::pcg32 rng(1000 + std::uint64_t(s));
            std::vector<photon::deposit> deposits;
            for (std::size_t i = 0; i < emitted; ++i) {
                const dvec3 w = photon::uniform_sphere(rng);
                if (!(w.z < 0)) continue;
                photon::deposit d;
                d.position = {-h / w.z * w.x, -h / w.z * w.y, 0.0};
                d.direction = glm::vec3(w);
                d.power = glm::vec3(float(phi / double(emitted)));
                deposits.push_back(d);
            }
            maps.emplace_back(std::move(deposits));
        }
        for (const std::size_t k : ks) {
            std::printf("%10zu %5zu |", emitted, k);
            const auto one = [&](auto filter) {
                photon::radiance_estimator est({.k = k}, filter);
                double sum = 0, sum2 = 0, var_sum = 0;
                const int points = 100;
                for (int i = 0; i < 10; ++i)
                    for (int j = 0; j < 10; ++j) {
                        const double x = -1.35 + 0.3 * i, y = -1.35 + 0.3 * j;
                        const double d2 = x * x + y * y + h * h;
                        const double truth = intensity * h / (d2 * std::sqrt(d2));
                        double s1 = 0, s2 = 0;
                        for (const photon::photon_map& m : maps) {
                            const double e = est.irradiance(m, {x, y, 0}, {0, 0, 1}).x / truth - 1;
                            s1 += e;
                            s2 += e * e;
                        }
                        const double mean = s1 / realisations;
                        var_sum += (s2 - realisations * mean * mean) / (realisations - 1);
                        sum += s1;
                        sum2 += s2;
                    }
                const double total = double(points * realisations);
                std::printf(" %+7.4f %6.4f %6.4f |", sum / total, std::sqrt(var_sum / points), std::sqrt(sum2 / total));
            };
            one(photon::box_filter{});
            one(photon::cone_filter{1.1});
            one(photon::simpson_filter{});
            std::printf("\n");
        }
    }
    rule();
    std::printf("derived for a locally uniform density: box bias 1/(k-1), sd ~ k/((k-1) sqrt(k-2)); cone 1.1 bias 0.231/(k-1);\n"
                "simpson bias 0, sd sqrt(1.8/(k-2)); the curvature of E adds about -(3/4) r^2 at the centre (r^2 ~ 4k/N)\n");
}

} // namespace

int main(int argc, char** argv) {
    const settings how = parse(argc, argv);
    std::printf("map-bench: %d repeats, %u hardware threads (a shared machine: see cpu)\n", how.repeats,
                photon::hardware_threads());
    if (how.table != "estimate") trees(how);
    if (how.table != "trees") estimate_table(how);
}
