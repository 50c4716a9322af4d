// The HDR image files against their formats: sRGB's transfer function at its defining points, the
// tone map's exposure, PFM's header and bottom-to-top rows, and (when built with OpenEXR) an EXR
// read back by OpenEXR's own reader, bit for bit in float.
#include <photon/io/hdr_image.hpp>
#ifdef PHOTON_TEST_WITH_OPENEXR
#include <photon/io/exr_image.hpp>

#include <OpenEXR/ImfInputFile.h>
#endif

#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

using namespace photon;

namespace {
hdr_image sample_image() {
    hdr_image im{3, 2, {}};
    for (int p = 0; p < 6; ++p) im.rgb.push_back(dvec3(0.1 * p, 1.0 + p, -0.5 * p + 1e-3));
    return im;
}
} // namespace

TEST_CASE("sRGB encoding: IEC 61966-2-1 at its breakpoint and ends, tone map scales by 2^stops") {
    CHECK(srgb_encode(0.0) == 0.0);
    CHECK(srgb_encode(1.0) == Approx(1.0).epsilon(1e-15));
    CHECK(srgb_encode(0.0031308) == Approx(12.92 * 0.0031308));
    CHECK(srgb_encode(0.0031309) == Approx(0.04045).epsilon(1e-4)); // the two pieces meet at 0.04045
    CHECK(srgb_encode(0.18) == Approx(0.4613561).epsilon(1e-6));      // middle gray
    CHECK(srgb_encode(2.0) == Approx(1.0));                           // clamped
    hdr_image im{1, 1, {dvec3(0.09, 0.18, 0.36)}};
    const raster r = tone_map(im, 1.0); // x2: 0.18, 0.36, 0.72
    CHECK(int(r.rgb[0]) == int(std::lround(srgb_encode(0.18) * 255)));
    CHECK(int(r.rgb[2]) == int(std::lround(srgb_encode(0.72) * 255)));
    CHECK(auto_exposure(hdr_image{1, 1, {dvec3(0.09)}}) == Approx(1.0)); // 0.09 x 2 = 0.18
}

TEST_CASE("PFM: header, little-endian floats, rows bottom to top") {
    const hdr_image im = sample_image();
    const std::string b = pfm_bytes(im);
    const std::string header = "PF\n3 2\n-1.0\n";
    REQUIRE(b.substr(0, header.size()) == header);
    REQUIRE(b.size() == header.size() + 6 * 12);
    // The file's first pixel is the image's bottom-left: row 1, column 0 (pixel index 3).
    float first[3];
    std::memcpy(first, b.data() + header.size(), 12);
    CHECK(first[0] == float(im.rgb[3].x));
    CHECK(first[1] == float(im.rgb[3].y));
    CHECK(first[2] == float(im.rgb[3].z));
}

#ifdef PHOTON_TEST_WITH_OPENEXR
TEST_CASE("EXR: OpenEXR reads back the float pixels, row 0 on top") {
    const hdr_image im = sample_image();
    const auto path = std::filesystem::temp_directory_path() / "photon-render-exr-test.exr";
    {
        std::ofstream out(path, std::ios::binary);
        const std::string bytes = exr_bytes(im);
        out.write(bytes.data(), std::streamsize(bytes.size()));
    }
    Imf::InputFile file(path.c_str());
    const auto window = file.header().dataWindow();
    REQUIRE(window.max.x - window.min.x + 1 == 3);
    REQUIRE(window.max.y - window.min.y + 1 == 2);
    std::vector<float> planes(18);
    Imf::FrameBuffer frame;
    const char* names[] = {"R", "G", "B"};
    for (int c = 0; c < 3; ++c)
        frame.insert(names[c], Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(planes.data() + 6 * c), sizeof(float),
                                          3 * sizeof(float)));
    file.setFrameBuffer(frame);
    file.readPixels(window.min.y, window.max.y);
    for (int p = 0; p < 6; ++p)
        for (int c = 0; c < 3; ++c) REQUIRE(planes[std::size_t(6 * c + p)] == float(im.rgb[std::size_t(p)][c]));
    std::filesystem::remove(path);
}
#endif
