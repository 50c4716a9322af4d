// photon-bench: every speed comparison of docs/performance.md, side by side in one run, as ratios.
//   photon-bench [--scene scenes/airball.txt] [--repeats 5] [--photons 250000] [--tmp DIR] [--only TABLE]
// Every option is checked before any work (exit 2 on a bad one, with the option named).
// Each line: the fastest and the median of the repeats, "spread" = (slowest - fastest) / median, and
// "cpu" = the median processor time of all threads (std::clock). Rates and ratios use the fastest
// repeat, the one least disturbed by other work on a shared machine; configurations being compared
// run in turns (time_interleaved, the one timing routine) so a change of load falls on all alike.
// On a busy machine wall-clock speed-ups shrink but cpu stays what the work costs.
// Tables (each its own function):
//   1. photons stored per second on the scene, spec and physical bundles, 1 thread and all;
//   2. ns per ray of scene::closest_hit against a bare loop over the same primitives, on the rays
//      the spec run casts (recorded);
//   3. the whole spec run (N caustic + N global, photon files written) against the bare ray
//      casting of the same rays, one thread (target: at most 1.3x);
//   4. photon files written and read against raw to_chars + fwrite / fread + from_chars of the
//      same bytes (target for writing: at most 1.2x);
//   5. the three photon files of 4N photons as text and as binary PLY (target: PLY >= 3x faster).
#include "bench_support.hpp"

#include <photon/io/output_plan.hpp>
#include <photon/io/photon_files.hpp>

#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

namespace {

struct settings {
    std::string scene = PHOTON_SCENES_DIR "/airball.txt";
    int repeats = 5;
    std::size_t photons = 250'000;
    std::string tmp = "/tmp/photon-bench";
    int only = 0; ///< one table (1 to 5), or 0: all
};

/// The options, each checked before any work (exit 2 on a bad one).
settings parse(int argc, char** argv) {
    settings s;
    for (bench::arguments args(argc, argv, "photon-bench",
                               "photon-bench [--scene FILE] [--repeats 1..1000] "
                               "[--photons 1..100000000] [--tmp DIR] [--only 1..5]");
         args.next();) {
        if (args.is("--scene")) s.scene = args.value();
        else if (args.is("--repeats")) s.repeats = int(args.whole(1, 1000));
        else if (args.is("--photons")) s.photons = std::size_t(args.whole(1, 100'000'000));
        else if (args.is("--tmp")) s.tmp = args.folder();
        else if (args.is("--only")) s.only = int(args.whole(1, 5));
        else args.unknown();
    }
    return s;
}

void rule() { std::printf("%s\n", std::string(96, '-').c_str()); }

void row(const char* what, const bench::timing& t, const std::string& rate, const std::string& ratio) {
    std::printf("%-44s %8.1f ms %8.1f ms %6.1f%% %8.1f ms  %-16s %s\n", what, 1e3 * t.best(), 1e3 * t.median(),
                t.spread_percent(), 1e3 * t.cpu, rate.c_str(), ratio.c_str());
}

std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

template <class Bundle>
std::function<void()> shoot_job(const bench::scene_t& scene, const settings& how, unsigned threads,
                                photon::stream_mode streams) {
    return [&scene, &how, threads, streams] {
        photon::photon_tracer<bench::scene_t, Bundle> tracer(
            scene, {.seed = 1, .threads = threads, .streams = streams});
        const auto r = tracer.shoot({how.photons, how.photons});
        bench::keep(r.caustic.photons.size());
    };
}

/// The three photon files as photon-shoot writes them (io/photon_files.hpp), all or nothing.
template <class Photons>
void write_photon_files(const std::filesystem::path& dir, const Photons& caustic, const Photons& global,
                        const photon::photon_file_options& options, unsigned threads) {
    photon::output_plan plan;
    photon::add_photon_files(plan, dir, caustic, global, options);
    photon::output_files files;
    plan.run(files, threads);
    files.commit();
}

/// The whole spec run as photon-shoot does it, minus the pictures: shoot, then the three photon
/// files written all or nothing.
template <class Bundle>
void spec_run(const bench::scene_t& scene, const settings& how, unsigned threads, const std::filesystem::path& dir) {
    photon::photon_tracer<bench::scene_t, Bundle> tracer(scene, {.seed = 1, .threads = threads});
    const auto r = tracer.shoot({how.photons, how.photons});
    write_photon_files(dir, r.caustic.photons, r.global.photons, {}, threads);
}

/// Table 5: the three photon files of 2N + 2N physical photons (4N photons formatted once, 8N
/// records written) as text and as binary PLY, 1 thread and all, in turns.
void ply_table(const bench::scene_t& scene, const settings& how, const std::filesystem::path& dir, unsigned all) {
    photon::photon_tracer<bench::scene_t, photon::physical_bundle> tracer(scene, {.seed = 1, .threads = all});
    const auto r = tracer.shoot({2 * how.photons, 2 * how.photons});
    const std::size_t n = r.caustic.photons.size() + r.global.photons.size();
    std::printf("5. the 3 photon files of %zu photons (%zu caustic + %zu global): text against binary PLY\n", n,
                r.caustic.photons.size(), r.global.photons.size());
    const photon::photon_file_options text{.text = true, .ply = false, .comments = {}};
    const photon::photon_file_options ply{.text = false, .ply = true, .comments = {"photon-bench"}};
    const auto timings = bench::time_interleaved(
        how.repeats, {[&] { write_photon_files(dir, r.caustic.photons, r.global.photons, text, 1); },
                      [&] { write_photon_files(dir, r.caustic.photons, r.global.photons, ply, 1); },
                      [&] { write_photon_files(dir, r.caustic.photons, r.global.photons, text, all); },
                      [&] { write_photon_files(dir, r.caustic.photons, r.global.photons, ply, all); }});
    const auto& [text_1, ply_1, text_n, ply_n] = std::tie(timings[0], timings[1], timings[2], timings[3]);
    const auto mb = [&](const char* file) { return double(std::filesystem::file_size(dir / file)) / 1e6; };
    const double text_mb = mb("caustic.txt") + mb("global.txt") + mb("photons.txt");
    const double ply_mb = mb("caustic.ply") + mb("global.ply") + mb("photons.ply");
    const auto rate = [&](const bench::timing& t, double megabytes) {
        return fmt("%.2f M/s", double(n) / t.best() / 1e6) + fmt(", %.0f MB/s", megabytes / t.best());
    };
    const std::string threads = std::to_string(all) + " threads";
    row("text (.txt), 1 thread", text_1, rate(text_1, text_mb), "1 (reference)");
    row("binary PLY (.ply), 1 thread", ply_1, rate(ply_1, ply_mb),
        fmt("%.2fx faster than text (target >= 3)", text_1.best() / ply_1.best()) +
            fmt(", medians %.2fx", text_1.median() / ply_1.median()) + fmt(", cpu %.2fx", text_1.cpu / ply_1.cpu));
    row(("text (.txt), " + threads).c_str(), text_n, rate(text_n, text_mb),
        fmt("%.2fx faster than 1 thread", text_1.best() / text_n.best()));
    row(("binary PLY (.ply), " + threads).c_str(), ply_n, rate(ply_n, ply_mb),
        fmt("%.2fx faster than text, ", text_n.best() / ply_n.best()) +
            fmt("medians %.2fx, ", text_n.median() / ply_n.median()) + fmt("cpu %.2fx, ", text_n.cpu / ply_n.cpu) +
            fmt("%.2fx than 1 thread", ply_1.best() / ply_n.best()));
}

/// Raw baseline: to_chars from `p` on; returns the end.
char* raw_format_at(const std::vector<photon::dvec3>& points, char* p, char* const end) {
    for (const auto& x : points) {
        p = std::to_chars(p, end, x.x).ptr;
        *p++ = ' ';
        p = std::to_chars(p, end, x.y).ptr;
        *p++ = ' ';
        p = std::to_chars(p, end, x.z).ptr;
        *p++ = '\n';
    }
    return p;
}

/// Raw baseline: to_chars into one buffer; returns the bytes written.
std::size_t raw_format(const std::vector<photon::dvec3>& points, std::vector<char>& buf) {
    buf.resize(points.size() * 3 * 25 + 16);
    return std::size_t(raw_format_at(points, buf.data(), buf.data() + buf.size()) - buf.data());
}

/// Raw baseline: one fopen, fwrite, fclose.
void raw_file(const std::filesystem::path& path, const char* bytes, std::size_t size) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) throw std::runtime_error("cannot write " + path.string());
    std::fwrite(bytes, 1, size, f);
    std::fclose(f);
}

/// Raw baseline: to_chars into one buffer, one fwrite.
void raw_write(const std::vector<photon::dvec3>& points, const std::filesystem::path& path, std::vector<char>& buf) {
    raw_file(path, buf.data(), raw_format(points, buf));
}

/// Raw baseline: one fread, from_chars over the bytes.
std::vector<photon::dvec3> raw_read(const std::filesystem::path& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw std::runtime_error("cannot read " + path.string());
    std::fseek(f, 0, SEEK_END);
    const long size = std::ftell(f);
    std::fseek(f, 0, SEEK_SET);
    std::vector<char> bytes(std::size_t(size) + 1, '\0');
    const std::size_t got = std::fread(bytes.data(), 1, std::size_t(size), f);
    std::fclose(f);
    std::vector<photon::dvec3> out;
    out.reserve(got / 40);
    const char* p = bytes.data();
    const char* const end = bytes.data() + got;
    while (p < end) {
        photon::dvec3 v;
        for (int k = 0; k < 3; ++k) {
            p = std::from_chars(p, end, v[k]).ptr;
            ++p; // the ' ' or '\n'
        }
        out.push_back(v);
    }
    return out;
}

std::string read_bytes(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// What every table needs.
struct context {
    const settings& how;
    const bench::scene_t& scene;
    unsigned all;                  ///< hardware threads
    std::filesystem::path dir;     ///< scratch folder
    double stored;                 ///< photons stored per run
    std::string n_threads;         ///< "N threads"
};

/// Table 2's rays and its bare loop, which table 3 compares with.
struct casting {
    double n_rays;
    bench::timing bare_hits;
    [[nodiscard]] std::string per_ray(const bench::timing& t) const {
        return fmt("%.1f ns/ray", 1e9 * t.best() / n_rays);
    }
};

/// 1. photons stored per second.
void shoot_table(const context& c) {
    const settings& how = c.how;
    const unsigned all = c.all;
    const double stored = c.stored;
    const auto& scene = c.scene;
    const std::string& n_threads = c.n_threads;
    rule();
    std::printf("1. shoot(): photons stored per second\n");
    using sm = photon::stream_mode;
    const auto shoots = bench::time_interleaved(
        how.repeats, {shoot_job<photon::spec_bundle>(scene, how, 1, sm::sequential),
                      shoot_job<photon::spec_bundle>(scene, how, 1, sm::keyed),
                      shoot_job<photon::spec_bundle>(scene, how, all, sm::keyed),
                      shoot_job<photon::physical_bundle>(scene, how, 1, sm::keyed),
                      shoot_job<photon::physical_bundle>(scene, how, all, sm::keyed)});
    const auto& [spec_seq, spec_key1, spec_keyn, phys_1, phys_n] =
        std::tie(shoots[0], shoots[1], shoots[2], shoots[3], shoots[4]);
    const auto per_second = [&](const bench::timing& t) { return fmt("%.2f M/s", stored / t.best() / 1e6); };
    row("spec, sequential (one srand), 1 thread", spec_seq, per_second(spec_seq), "1 (reference)");
    row("spec, keyed, 1 thread", spec_key1, per_second(spec_key1),
        fmt("%.2fx the sequential time", spec_key1.best() / spec_seq.best()));
    row(("spec, keyed, " + n_threads).c_str(), spec_keyn, per_second(spec_keyn),
        fmt("%.2fx faster than keyed 1 thread", spec_key1.best() / spec_keyn.best()) +
            fmt(", %.2fx than sequential", spec_seq.best() / spec_keyn.best()));
    row("physical, keyed, 1 thread", phys_1, per_second(phys_1), "1 (reference)");
    row(("physical, keyed, " + n_threads).c_str(), phys_n, per_second(phys_n),
        fmt("%.2fx faster than 1 thread", phys_1.best() / phys_n.best()));
}

/// 2. closest hit: library against the bare loop, on the rays the spec run casts.
casting closest_hit_table(const context& c) {
    const settings& how = c.how;
    const auto& scene = c.scene;
    rule();
    std::vector<photon::ray_t> rays;
    {
        const bench::recording_scene recorder{&scene, &rays};
        photon::photon_tracer<bench::recording_scene, photon::spec_bundle> tracer(recorder, {.seed = 1});
        const auto r = tracer.shoot({how.photons, how.photons});
        bench::keep(r.global.photons.size());
    }
    const double n_rays = double(rays.size());
    std::printf("2. closest hit on the %zu rays the spec run casts (recorded), one thread\n", rays.size());
    const bench::bare_scene bare(scene);
    std::size_t disagree = 0;
    for (const auto& r : rays) {
        const auto a = scene.closest_hit(r);
        const auto b = bare.closest_hit(r);
        if ((a ? int(a->surface) : -1) != b.surface || (a && a->point != b.point)) ++disagree;
    }
    const auto hits = bench::time_interleaved(how.repeats, {[&] {
                                                                double sum = 0.0;
                                                                for (const auto& r : rays)
                                                                    if (const auto h = scene.closest_hit(r))
                                                                        sum += h->t + h->point.x + h->normal.y;
                                                                bench::keep(sum);
                                                            },
                                                            [&] {
                                                                double sum = 0.0;
                                                                for (const auto& r : rays)
                                                                    if (const auto h = bare.closest_hit(r);
                                                                        h.surface >= 0)
                                                                        sum += h.t + h.point.x + h.normal.y;
                                                                bench::keep(sum);
                                                            }});
    const auto& [library_hits, bare_hits] = std::tie(hits[0], hits[1]);
    const casting cast{n_rays, bare_hits};
    const auto per_ray = [&](const bench::timing& t) { return cast.per_ray(t); };
    row("bare loop over the same primitives (limit)", bare_hits, per_ray(bare_hits), "1 (reference)");
    row("scene::closest_hit", library_hits, per_ray(library_hits),
        fmt("%.2fx the bare loop", library_hits.best() / bare_hits.best()) +
            fmt(" (%.0f rays disagree)", double(disagree)));
    return cast;
}

/// 3. the whole spec run against bare ray casting.
void spec_run_table(const context& c, const casting& cast) {
    const settings& how = c.how;
    const auto& scene = c.scene;
    const unsigned all = c.all;
    const std::filesystem::path& dir = c.dir;
    const std::string& n_threads = c.n_threads;
    const double n_rays = cast.n_rays;
    const bench::timing& bare_hits = cast.bare_hits;
    const auto per_ray = [&](const bench::timing& t) { return cast.per_ray(t); };
    rule();
    std::printf("3. the spec run (shoot + 3 photon files written) against casting its rays, one thread\n");
    const auto runs = bench::time_interleaved(how.repeats, {[&] { spec_run<photon::spec_bundle>(scene, how, 1, dir); },
                                                            [&] { spec_run<photon::spec_bundle>(scene, how, all, dir); }});
    const auto& [run_1, run_n] = std::tie(runs[0], runs[1]);
    // What any implementation of the same algorithm and output must also do, done barely: the
    // emission directions of every emitted photon, and the three files written raw.
    std::uint64_t emitted = 0;
    std::vector<photon::dvec3> caustic_points, global_points;
    {
        photon::photon_tracer<bench::scene_t, photon::spec_bundle> tracer(scene, {.seed = 1});
        const auto r = tracer.shoot({how.photons, how.photons});
        emitted = r.caustic.stats.emitted + r.global.stats.emitted;
        for (const auto& p : r.caustic.photons) caustic_points.push_back(p.position());
        for (const auto& p : r.global.photons) global_points.push_back(p.position());
    }
    const auto directions = bench::time_interleaved(how.repeats, {[&] {
        photon::spec_rand rng(1);
        double sum = 0.0;
        for (std::uint64_t i = 0; i < emitted; ++i) sum += glm::normalize(photon::genrand_hemisphere(rng)).x;
        bench::keep(sum);
    }})[0];
    std::vector<char> scratch;
    scratch.resize((caustic_points.size() + global_points.size()) * 3 * 25 + 16);
    const auto raw_files = bench::time_interleaved(how.repeats, {[&] { // formatted once, as photon-shoot does
        char* const begin = scratch.data();
        char* const end = scratch.data() + scratch.size();
        char* const middle = raw_format_at(caustic_points, begin, end);
        char* const last = raw_format_at(global_points, middle, end);
        raw_file(dir / "raw-caustic.txt", begin, std::size_t(middle - begin));
        raw_file(dir / "raw-global.txt", middle, std::size_t(last - middle));
        raw_file(dir / "raw-photons.txt", begin, std::size_t(last - begin));
    }})[0];
    const double floor_seconds = bare_hits.best() + directions.best() + raw_files.best();
    row("bare ray casting of the same rays", bare_hits, per_ray(bare_hits), "1 (reference)");
    row("  + bare spec directions of emitted photons", directions, fmt("%.1f ns/photon", 1e9 * directions.best() / double(emitted)),
        fmt("%.2fx the bare casting", directions.best() / bare_hits.best()));
    row("  + the 3 files: to_chars once, 3 fwrites", raw_files, "",
        fmt("%.2fx the bare casting", raw_files.best() / bare_hits.best()));
    std::printf("%-44s %8.1f ms %41s %.2fx the bare casting: no implementation goes below\n",
                "  = floor for the same output", 1e3 * floor_seconds, "", floor_seconds / bare_hits.best());
    row("spec run, 1 thread (sequential)", run_1, fmt("%.0f ns/ray", 1e9 * run_1.best() / n_rays),
        fmt("%.2fx the bare casting (target <= 1.3), ", run_1.best() / bare_hits.best()) +
            fmt("%.2fx the floor", run_1.best() / floor_seconds));
    row(("spec run, " + n_threads + " (keyed)").c_str(), run_n, fmt("%.0f ns/ray", 1e9 * run_n.best() / n_rays),
        fmt("%.2fx faster than 1 thread", run_1.best() / run_n.best()));
}

/// 4. photon files written and read against raw to_chars + fwrite / fread + from_chars.
void file_table(const context& c) {
    const settings& how = c.how;
    const auto& scene = c.scene;
    const std::filesystem::path& dir = c.dir;
    rule();
    photon::photon_tracer<bench::scene_t, photon::spec_bundle> tracer(scene, {.seed = 1});
    const auto caustic = tracer.shoot_caustic(how.photons);
    std::vector<photon::dvec3> points;
    for (const auto& p : caustic.photons) points.push_back(p.position());
    std::printf("4. photon files: %zu caustic photons, written and read back\n", points.size());
    const auto lib_path = dir / "library.txt", raw_path = dir / "raw.txt";
    // Small and at the mercy of the page cache: more repeats, in turns.
    std::vector<char> raw_buffer;
    const auto writes = bench::time_interleaved(5 * how.repeats, {[&] { raw_write(points, raw_path, raw_buffer); },
                                                                  [&] {
                                                                      photon::output_files files;
                                                                      photon::positions_text text;
                                                                      text.append(caustic.photons);
                                                                      files.write(lib_path, text.view());
                                                                      files.commit();
                                                                  }});
    const auto& [raw_w, lib_write] = std::tie(writes[0], writes[1]);
    const bool same_bytes = read_bytes(lib_path) == read_bytes(raw_path);
    const double mb = double(std::filesystem::file_size(raw_path)) / 1e6;
    const auto per_mb = [&](const bench::timing& t) { return fmt("%.0f MB/s", mb / t.best()); };
    row("raw to_chars + fwrite", raw_w, per_mb(raw_w), "1 (reference)");
    row("positions_text + output_files", lib_write, per_mb(lib_write),
        fmt("%.2fx the raw write (target <= 1.2)", lib_write.best() / raw_w.best()) +
            (same_bytes ? ", same bytes" : ", BYTES DIFFER"));
    std::vector<photon::dvec3> lib_points, raw_points;
    const auto reads = bench::time_interleaved(5 * how.repeats, {[&] { raw_points = raw_read(raw_path); },
                                                                 [&] { lib_points = photon::read_positions(lib_path); }});
    const auto& [raw_r, lib_r] = std::tie(reads[0], reads[1]);
    row("raw fread + from_chars", raw_r, per_mb(raw_r), "1 (reference)");
    row("read_positions (checked, positioned errors)", lib_r, per_mb(lib_r),
        fmt("%.2fx the raw read", lib_r.best() / raw_r.best()) +
            (lib_points == points && raw_points == points ? ", round trip exact" : ", ROUND TRIP DIFFERS"));
}

} // namespace

int main(int argc, char** argv) {
    const settings how = parse(argc, argv);
    const bench::scene_t scene = bench::load_scene_or_exit("photon-bench", how.scene);
    const unsigned all = photon::hardware_threads();
    const std::filesystem::path dir = how.tmp;
    std::filesystem::create_directories(dir);
    const context c{how, scene, all, dir, 2.0 * double(how.photons), std::to_string(all) + " threads"};

    std::printf("photon-bench: %s, %zu caustic + %zu global photons, %d repeats, %u hardware threads\n",
                how.scene.c_str(), how.photons, how.photons, how.repeats, all);
    std::printf("%-44s %11s %11s %7s %11s  %-16s %s\n", "", "fastest", "median", "spread", "cpu", "rate",
                "ratio (of the fastest runs)");
    const auto wanted = [&](int table) { return how.only == 0 || how.only == table; };
    if (wanted(1)) shoot_table(c);
    if (wanted(2) || wanted(3)) {
        const auto rays = closest_hit_table(c);
        if (wanted(3)) spec_run_table(c, rays);
    }
    if (wanted(4)) file_table(c);
    rule();
    if (wanted(5)) ply_table(scene, how, dir, all);
    rule();
    return 0;
}
