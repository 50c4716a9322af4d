#pragma once
// PNG encoding shared by the example programs (photon-shoot, photon-maps, photon-render): one
// stb_image_write call, the bytes handed to any sink with append(std::string_view).
#include <photon/io/picture.hpp>

#include <stb_image_write.h>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace photon::examples {

/// Encodes `image` as PNG into `out` (a std::string, an output_piece, ...). stb_image_write keeps
/// no state between calls: one picture a thread at a time is safe.
template <class Sink>
void append_png(const photon::raster& image, Sink& out) {
    const auto append = [](void* context, void* data, int size) {
        static_cast<Sink*>(context)->append(std::string_view(static_cast<const char*>(data), std::size_t(size)));
    };
    if (!stbi_write_png_to_func(append, &out, image.width, image.height, 3, image.rgb.data(), image.width * 3))
        throw std::runtime_error("cannot encode a PNG picture");
}

/// `image` as PNG bytes.
inline std::string png_bytes(const photon::raster& image) {
    std::string bytes;
    append_png(image, bytes);
    return bytes;
}

} // namespace photon::examples
