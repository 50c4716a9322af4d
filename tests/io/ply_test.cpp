// Binary PLY photon files read back by a reader that is not ours, OpenMesh's (IO::read_mesh with
// custom properties): every photon's position, power, direction and surface as written; and the
// header exactly as the PLY format gives it.
#include <photon/io/output_plan.hpp>
#include <photon/io/photon_files.hpp>
#include <photon/io/ply.hpp>
#include <photon/mesh/openmesh_io.hpp> // detail::mute_openmesh
#include <photon/store/storage.hpp>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

struct double_traits : OpenMesh::DefaultTraits {
    using Point = OpenMesh::Vec3d;
};
using cloud = OpenMesh::TriMesh_ArrayKernelT<double_traits>;

std::filesystem::path fresh_dir() {
    const auto dir = std::filesystem::temp_directory_path() / ("photon-ply-test-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

std::string read_bytes(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Photons whose every field differs from photon to photon: irrational positions of many
// magnitudes and signs, powers, unit directions, surfaces 0 to 6.
photon::pointer_storage photons(std::size_t n, double shift) {
    photon::pointer_storage out;
    for (std::size_t i = 0; i < n; ++i) {
        const double a = std::sqrt(double(i) + shift), b = double(i) * 0.618033988749895 + shift;
        const photon::dvec3 direction = glm::normalize(photon::dvec3(std::cos(b), std::sin(b), -a));
        photon::photon_t p({a, -b / 7.0, std::pow(10.0, double(i % 30) - 15.0) * (i % 2 ? -a : a)}, direction,
                           photon::dvec3(100.0 / (1.0 + a), 3.0 * b, 0.5));
        p.stick(p.position(), std::uint32_t(i % 7));
        out.push_back(p);
    }
    return out;
}

template <class T>
T property(const cloud& m, const char* name, cloud::VertexHandle v) {
    OpenMesh::VPropHandleT<T> h;
    REQUIRE(m.get_property_handle(h, name));
    return m.property(h, v);
}

// What OpenMesh read from a file, against the photons `first` then `second`.
struct read_back {
    bool read = false;            // read_mesh succeeded
    std::size_t vertices = 0;     // vertices it read
    std::size_t wrong_points = 0; // photons whose position is off by more than float rounding
    std::size_t wrong_fields = 0; // photons whose power, direction or surface differs
};

template <class Photons>
read_back read_with_openmesh(const std::filesystem::path& file, const Photons& first, const Photons& second) {
    read_back out;
    cloud m;
    OpenMesh::IO::Options options = OpenMesh::IO::Options::Custom;
    {
        const photon::detail::mute_openmesh mute;
        out.read = OpenMesh::IO::read_mesh(m, file.string(), options);
    }
    out.vertices = m.n_vertices();
    if (!out.read || out.vertices != first.size() + second.size()) return out;
    std::size_t index = 0;
    for (const auto* photons : {&first, &second})
        for (std::size_t i = 0; i < photons->size(); ++i, ++index) {
            const photon::photon_t& p = (*photons)[i];
            const cloud::VertexHandle v(static_cast<int>(index));
            // OpenMesh 9 parses PLY positions through a float, whatever the file's type (see
            // tests/mesh/test_io.cpp): within half a float ulp, 2^-24 |x|.
            const auto at = m.point(v);
            bool near = true;
            for (int k = 0; k < 3; ++k)
                near = near && std::abs(at[k] - p.position()[k]) <= 0x1p-24 * std::abs(p.position()[k]);
            out.wrong_points += near ? 0 : 1;
            // The floats and the uint are read as themselves: exact.
            const bool same = property<float>(m, "power_r", v) == float(p.power().x) &&
                              property<float>(m, "power_g", v) == float(p.power().y) &&
                              property<float>(m, "power_b", v) == float(p.power().z) &&
                              property<float>(m, "dx", v) == float(p.direction().x) &&
                              property<float>(m, "dy", v) == float(p.direction().y) &&
                              property<float>(m, "dz", v) == float(p.direction().z) &&
                              property<unsigned>(m, "surface", v) == p.surface();
            out.wrong_fields += same ? 0 : 1;
        }
    return out;
}

// Checks that OpenMesh reads `file` as the photons `first` then `second`.
template <class Photons>
void check_read_back(const std::filesystem::path& file, const Photons& first, const Photons& second) {
    INFO(file.string());
    const read_back r = read_with_openmesh(file, first, second);
    REQUIRE(r.read);
    REQUIRE(r.vertices == first.size() + second.size());
    CHECK(r.wrong_points == 0);
    CHECK(r.wrong_fields == 0);
}

} // namespace

TEST_CASE("the PLY header is the PLY format's: magic, format, comments, element, properties", "[io][ply]") {
    const std::vector<std::string> comments = {"scene a.txt, seed 1", "two\nlines\r"};
    CHECK(photon::ply_header(3, comments) ==
          "ply\n"
          "format binary_little_endian 1.0\n"
          "comment scene a.txt, seed 1\n"
          "comment two lines \n" // a comment is one line: newlines become spaces
          "element vertex 3\n"
          "property double x\nproperty double y\nproperty double z\n"
          "property float power_r\nproperty float power_g\nproperty float power_b\n"
          "property float dx\nproperty float dy\nproperty float dz\n"
          "property uint surface\n"
          "end_header\n");
    // The record: the property types' sizes, no padding.
    CHECK(photon::ply_record_size == 3 * sizeof(double) + 6 * sizeof(float) + sizeof(std::uint32_t));
}

TEST_CASE("OpenMesh reads photon-shoot's PLY files back: every photon, every field", "[io][ply]") {
    const auto dir = fresh_dir();
    // More caustic photons than one formatting chunk, so the pieces of several jobs are joined.
    const auto caustic = photons(photon::photon_file_chunk * 2 + 123, 0.25);
    const auto global = photons(1001, 5e3);
    for (const unsigned threads : {1u, 2u}) {
        INFO("threads " << threads);
        photon::output_plan plan;
        photon::add_photon_files(plan, dir, caustic, global,
                                 {.text = true, .ply = true, .comments = {"photon-shoot test.txt, seed 9"}});
        photon::output_files files;
        plan.run(files, threads);
        files.commit();
        const photon::pointer_storage none;
        check_read_back(dir / "caustic.ply", caustic, none);
        check_read_back(dir / "global.ply", global, none);
        check_read_back(dir / "photons.ply", caustic, global);
        // The size the header promises, to the byte, and the comments in it.
        const std::string bytes = read_bytes(dir / "photons.ply");
        const std::size_t body = bytes.find("end_header\n") + 11;
        CHECK(bytes.size() - body == (caustic.size() + global.size()) * photon::ply_record_size);
        CHECK(bytes.find("comment photon-shoot test.txt, seed 9\n") < body);
        CHECK(bytes.find("element vertex " + std::to_string(caustic.size() + global.size()) + "\n") < body);
        CHECK(std::filesystem::exists(dir / "photons.txt")); // both formats
    }
    std::filesystem::remove_all(dir);
}

TEST_CASE("an empty PLY photon file is a valid one", "[io][ply]") {
    const auto dir = fresh_dir();
    const photon::pointer_storage none;
    photon::output_plan plan;
    photon::add_photon_files(plan, dir, none, none, {.text = false, .ply = true, .comments = {}});
    photon::output_files files;
    plan.run(files, 2);
    files.commit();
    CHECK_FALSE(std::filesystem::exists(dir / "photons.txt"));
    check_read_back(dir / "photons.ply", none, none);
    std::filesystem::remove_all(dir);
}

TEST_CASE("the read-back check finds one photon changed in the file", "[io][ply]") {
    // The companion of the test above: the same check on a file where one photon's dy and
    // another's x were changed after writing must report exactly those two photons.
    const auto dir = fresh_dir();
    const auto caustic = photons(500, 0.25);
    const photon::pointer_storage none;
    photon::output_plan plan;
    photon::add_photon_files(plan, dir, caustic, none, {.text = false, .ply = true, .comments = {}});
    photon::output_files files;
    plan.run(files, 1);
    files.commit();
    std::string bytes = read_bytes(dir / "caustic.ply");
    const std::size_t body = bytes.find("end_header\n") + 11;
    const float other_dy = float(caustic[17].direction().y) + 0.25f;
    photon::detail::put_little_endian(bytes.data() + body + 17 * photon::ply_record_size + 3 * 8 + 4 * 4, other_dy); // dy of photon 17
    const double other_x = caustic[300].position().x * 1.001;
    photon::detail::put_little_endian(bytes.data() + body + 300 * photon::ply_record_size, other_x); // x of photon 300
    std::ofstream(dir / "changed.ply", std::ios::binary) << bytes;
    const read_back r = read_with_openmesh(dir / "changed.ply", caustic, none);
    REQUIRE(r.read);
    CHECK(r.wrong_fields == 1);
    CHECK(r.wrong_points == 1);
    std::filesystem::remove_all(dir);
}
