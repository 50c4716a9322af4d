#pragma once
/// \file
/// The OpenEXR file of an `hdr_image` (io/hdr_image.hpp: linear RGB, row 0 on top), in memory:
/// three FLOAT channels R, G, B (32-bit, so nothing a renderer computes is rounded to half),
/// ZIP compression, the data window the image's size, row 0 the top row as EXR's increasing-y order
/// has it. Needs OpenEXR (link photon::openexr); the only photon header that includes it.
#include <photon/io/hdr_image.hpp>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfOutputFile.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace photon {

namespace detail {
/// An OpenEXR output stream into a std::string.
class exr_memory_stream final : public Imf::OStream {
public:
    exr_memory_stream() : Imf::OStream("memory") {}
    void write(const char c[], int n) override {
        const std::size_t end = position_ + std::size_t(n);
        if (bytes_.size() < end) bytes_.resize(end);
        std::memcpy(bytes_.data() + position_, c, std::size_t(n));
        position_ = end;
    }
    std::uint64_t tellp() override { return position_; }
    void seekp(std::uint64_t pos) override { position_ = std::size_t(pos); }
    /// What was written.
    [[nodiscard]] std::string take() { return std::move(bytes_); }

private:
    std::string bytes_;
    std::size_t position_ = 0;
};
} // namespace detail

/// The image as an OpenEXR file (see the file comment). Throws what OpenEXR throws on failure.
[[nodiscard]] inline std::string exr_bytes(const hdr_image& image) {
    const std::size_t n = std::size_t(image.width) * std::size_t(image.height);
    std::vector<float> planes(3 * n);
    for (std::size_t p = 0; p < n; ++p)
        for (std::size_t c = 0; c < 3; ++c) planes[c * n + p] = static_cast<float>(image.rgb[p][int(c)]);
    Imf::Header header(image.width, image.height);
    header.compression() = Imf::ZIP_COMPRESSION;
    const char* names[] = {"R", "G", "B"};
    Imf::FrameBuffer frame;
    for (std::size_t c = 0; c < 3; ++c) {
        header.channels().insert(names[c], Imf::Channel(Imf::FLOAT));
        frame.insert(names[c], Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(planes.data() + c * n), sizeof(float),
                                          sizeof(float) * std::size_t(image.width)));
    }
    detail::exr_memory_stream stream;
    {
        Imf::OutputFile file(stream, header);
        file.setFrameBuffer(frame);
        file.writePixels(image.height);
    }
    return stream.take();
}

} // namespace photon
