// png-bench: the PNG encoders Debian has, on photon-shoot's three airball pictures (docs/performance.md,
// "Output in parallel"): stb_image_write (what photon-shoot uses), libpng and libspng, each at its
// default compression, one thread, in turns. Each line: the fastest and median wall-clock time, the
// median processor time (the ratio uses it: on a shared machine it is what the work costs), the
// bytes, and whether stb_image decodes the file to the same pixels.
//   png-bench [--scene scenes/airball.txt] [--repeats 9]
#include "bench_support.hpp"

#include <png.h>
#include <spng.h>
#include <stb_image.h>
#include <stb_image_write.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace {

std::string stb_png(const photon::raster& image) {
    std::string bytes;
    const auto append = [](void* context, void* data, int size) {
        static_cast<std::string*>(context)->append(static_cast<const char*>(data), std::size_t(size));
    };
    if (!stbi_write_png_to_func(append, &bytes, image.width, image.height, 3, image.rgb.data(), image.width * 3))
        throw std::runtime_error("stb: cannot encode");
    return bytes;
}

std::string libpng_png(const photon::raster& image) {
    std::string bytes;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png_create_info_struct(png);
    if (!png || !info || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        throw std::runtime_error("libpng: cannot encode");
    }
    png_set_write_fn(
        png, &bytes,
        [](png_structp p, png_bytep data, png_size_t size) {
            static_cast<std::string*>(png_get_io_ptr(p))->append(reinterpret_cast<const char*>(data), size);
        },
        nullptr);
    png_set_IHDR(png, info, png_uint_32(image.width), png_uint_32(image.height), 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < image.height; ++y)
        png_write_row(png, image.rgb.data() + std::size_t(y) * std::size_t(image.width) * 3);
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    return bytes;
}

std::string spng_png(const photon::raster& image) {
    const std::unique_ptr<spng_ctx, void (*)(spng_ctx*)> ctx(spng_ctx_new(SPNG_CTX_ENCODER), spng_ctx_free);
    if (!ctx) throw std::runtime_error("spng: no context");
    spng_set_option(ctx.get(), SPNG_ENCODE_TO_BUFFER, 1);
    spng_ihdr ihdr{};
    ihdr.width = std::uint32_t(image.width);
    ihdr.height = std::uint32_t(image.height);
    ihdr.bit_depth = 8;
    ihdr.color_type = SPNG_COLOR_TYPE_TRUECOLOR;
    spng_set_ihdr(ctx.get(), &ihdr);
    if (spng_encode_image(ctx.get(), image.rgb.data(), image.rgb.size(), SPNG_FMT_PNG, SPNG_ENCODE_FINALIZE) != 0)
        throw std::runtime_error("spng: cannot encode");
    std::size_t size = 0;
    int error = 0;
    void* buffer = spng_get_png_buffer(ctx.get(), &size, &error);
    if (!buffer || error) throw std::runtime_error("spng: no buffer");
    std::string bytes(static_cast<const char*>(buffer), size);
    std::free(buffer);
    return bytes;
}

// Whether `png` decodes (by stb_image, a fourth implementation) to exactly `image`'s pixels.
bool decodes_to(const std::string& png, const photon::raster& image) {
    int w = 0, h = 0, n = 0;
    unsigned char* pixels = stbi_load_from_memory(reinterpret_cast<const unsigned char*>(png.data()), int(png.size()),
                                                  &w, &h, &n, 3);
    const bool same = pixels && w == image.width && h == image.height &&
                      std::memcmp(pixels, image.rgb.data(), image.rgb.size()) == 0;
    stbi_image_free(pixels);
    return same;
}

} // namespace

int main(int argc, char** argv) {
    std::string scene_path = PHOTON_SCENES_DIR "/airball.txt";
    int repeats = 9;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string a = argv[i];
        if (a == "--scene") scene_path = argv[i + 1];
        else if (a == "--repeats") repeats = std::max(1, std::atoi(argv[i + 1]));
    }
    const bench::scene_t scene = bench::load_scene(scene_path);
    // The pictures of photon-shoot's run: 250k + 250k keyed spec photons.
    photon::photon_tracer<bench::scene_t, photon::spec_bundle> tracer(
        scene, {.seed = 1, .streams = photon::stream_mode::keyed});
    const auto r = tracer.shoot({250'000, 250'000});
    const photon::camera view = scene.view().value_or(photon::camera{});
    std::vector<photon::dvec3> colours;
    for (const auto& s : scene.surfaces()) colours.push_back(photon::display_colour(scene.materials()[s.material]));
    const auto by_surface = [&](const photon::photon_t& p) {
        return p.surface() < colours.size() ? colours[p.surface()] : photon::dvec3(1.0);
    };
    photon::photon_picture caustic(view), global(view), both(view);
    caustic.add_all(r.caustic.photons, by_surface);
    global.add_all(r.global.photons, by_surface);
    both.add_all(r.global.photons, by_surface);
    both.add_all(r.caustic.photons, [](const photon::photon_t&) { return photon::dvec3(1.0, 0.8, 0.25); });
    const std::vector<std::pair<const char*, photon::raster>> images = {
        {"caustic", caustic.render()}, {"global", global.render()}, {"photons", both.render()}};
    std::printf("png-bench: %s pictures %dx%d, %d repeats, one thread, each encoder's default compression\n",
                scene_path.c_str(), view.width, view.height, repeats);
    std::printf("%-26s %10s %10s %10s %9s %s\n", "", "fastest", "median", "cpu", "bytes", "ratio (cpu)");
    using encoder = std::string (*)(const photon::raster&);
    const std::vector<std::pair<const char*, encoder>> encoders = {
        {"stb_image_write", stb_png}, {"libpng 1.6", libpng_png}, {"libspng 0.7", spng_png}};
    for (const auto& [name, image] : images) {
        std::vector<std::function<void()>> jobs;
        std::vector<std::string> out(encoders.size());
        for (std::size_t e = 0; e < encoders.size(); ++e)
            jobs.push_back([&, e] { out[e] = encoders[e].second(image); });
        const auto t = bench::time_interleaved(repeats, jobs);
        for (std::size_t e = 0; e < encoders.size(); ++e)
            std::printf("%-8s %-17s %7.1f ms %7.1f ms %7.1f ms %9zu %.2fx stb's time%s\n", name, encoders[e].first,
                        1e3 * t[e].best(), 1e3 * t[e].median(), 1e3 * t[e].cpu, out[e].size(), t[e].cpu / t[0].cpu,
                        decodes_to(out[e], image) ? "" : ", PIXELS DIFFER");
    }
    return 0;
}
