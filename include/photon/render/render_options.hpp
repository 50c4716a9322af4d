#pragma once
/// \file
/// `render_options`: the settings every rendering method shares (photon map, light tracing, SPPM),
/// and the stream key of a camera pixel. Conventions:
/// - the film is the scene camera's W x H unless `width`/`height` override it (the image plane and
///   viewpoint stay the camera's: a smaller film samples the same view more coarsely);
/// - a method reports progress through `progress(fraction)` (0 to 1) when set; the library never
///   prints. It may be called from any worker thread, but never from two at once;
/// - `check` names the first bad option, so that a program can refuse it before any work.
/// Camera streams: pixel p (row-major index, row 0 on top) of render pass `iteration` draws only
/// from `pcg32::keyed(camera_stream(seed, p, iteration))`: the light field of the id is
/// `camera_light` (2^24 - 1), which no scene light has (a scene with that many lights is refused by
/// `check_lights`), so camera streams never meet a photon's.
#include <photon/random/keys.hpp>
#include <photon/scene/camera.hpp>
#include <photon/trace/batch_sharing.hpp>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

namespace photon {

/// The light index camera streams use (keys.hpp: light < 2^24); no scene light has it.
inline constexpr std::uint32_t camera_light = (1u << 24) - 1;

/// The stream of pixel `pixel` (row-major, top row first) in render pass `iteration` (0 for a
/// one-shot render; SPPM's iteration; < 2^40).
[[nodiscard]] constexpr stream_id camera_stream(std::uint64_t seed, std::uint64_t pixel,
                                                std::uint64_t iteration = 0) noexcept {
    return stream_id{seed, camera_light, stream_pass::caustic, iteration, pixel};
}

/// Settings every rendering method shares.
struct render_options {
    int width = 0;                 ///< film columns; 0: the camera's pixeldim W
    int height = 0;                ///< film rows; 0: the camera's pixeldim H
    int samples_per_pixel = 4;     ///< jittered camera rays a pixel (see pixel_loop.hpp)
    unsigned threads = 1;          ///< worker threads; 0: every hardware thread
    std::uint64_t seed = 1;        ///< the run's seed (camera and photon streams)
    std::function<void(double)> progress{}; ///< called with the fraction done, when set
    int first_row = 0; ///< camera passes render rows [first_row, first_row + rows) only (row 0 on top)
    int rows = 0;      ///< 0: every row from first_row on; the rows not rendered stay black
    batch_sharing* sharing = nullptr; ///< photon passes: the processes sharing each batch (null: alone)
};

/// The camera a film of `options` is rendered through: the scene's, its pixel counts replaced by
/// options.width / options.height where those are > 0.
[[nodiscard]] inline camera film_camera(camera c, const render_options& options) noexcept {
    if (options.width > 0) c.width = options.width;
    if (options.height > 0) c.height = options.height;
    return c;
}

/// The first bad shared option, named as a program spells it (e.g. "--width: must be >= 2"),
/// or nothing. A film needs W, H >= 2: the camera maps pixel i to i / (W - 1).
[[nodiscard]] inline std::optional<std::string> check(const render_options& options, const camera& c) {
    const camera f = film_camera(c, options);
    if (options.width < 0 || f.width < 2) return "--width: must be at least 2 (got " + std::to_string(f.width) + ")";
    if (options.height < 0 || f.height < 2)
        return "--height: must be at least 2 (got " + std::to_string(f.height) + ")";
    if (options.first_row < 0 || options.rows < 0 || options.first_row + options.rows > f.height)
        return "rows [" + std::to_string(options.first_row) + ", " + std::to_string(options.first_row + options.rows) +
               ") are not rows of the film";
    if (options.samples_per_pixel < 1)
        return "--spp: must be at least 1 (got " + std::to_string(options.samples_per_pixel) + ")";
    return std::nullopt;
}

/// Refuses (with a message) a scene whose lights would reach `camera_light`.
[[nodiscard]] inline std::optional<std::string> check_lights(std::size_t lights) {
    if (lights >= camera_light) return "the scene has " + std::to_string(lights) + " lights: at most 16777214";
    return std::nullopt;
}

} // namespace photon
