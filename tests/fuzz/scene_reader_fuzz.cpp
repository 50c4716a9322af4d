// libFuzzer target for the scene reader: parse_scene on arbitrary bytes, in strict and lenient
// mode, then make_scene on whatever parses. It must never crash, hang or leak; parse_error is the
// expected failure, and any other exception is a bug (it escapes and libFuzzer reports it).
// Built by tests/fuzz/run with clang++-14 -fsanitize=fuzzer,address,undefined.
#include <photon/scene/build.hpp>
#include <photon/scene/parser.hpp>

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace {
using scene_type = photon::scene<photon::sphere, photon::plane>;

void read(std::string_view text, bool lenient) {
    try {
        const auto description = photon::parse_scene(text, "<fuzz>", {.lenient = lenient});
        const auto scene = photon::make_scene<scene_type>(description);
        // Touch what was built, so the optimiser keeps it.
        volatile std::size_t n = scene.surfaces().size() + scene.lights().size() + scene.materials().size();
        (void)n;
    } catch (const photon::parse_error& e) {
        volatile std::size_t n = e.message().size() + std::size_t(e.line()) + std::size_t(e.column());
        (void)n;
    }
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    read(text, false);
    read(text, true);
    return 0;
}
