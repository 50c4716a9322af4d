// Mesh files: every format written with OpenMesh's writers reads back as the same triangles;
// broken files fail with a message that names them.
#include "support.hpp"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <fstream>
#include <unistd.h>

using namespace photon;

namespace {

struct double_traits : OpenMesh::DefaultTraits {
    using Point = OpenMesh::Vec3d;
    using Normal = OpenMesh::Vec3d;
};
using om_mesh = OpenMesh::TriMesh_ArrayKernelT<double_traits>;

std::filesystem::path scratch_dir() {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("photon-test-mesh-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return dir;
}

om_mesh to_openmesh(const indexed_mesh<double>& m) {
    om_mesh out;
    std::vector<om_mesh::VertexHandle> vh;
    for (const auto& v : m.vertices) vh.push_back(out.add_vertex({v.x, v.y, v.z}));
    for (const auto& t : m.triangles) out.add_face(vh[t[0]], vh[t[1]], vh[t[2]]);
    return out;
}

// Largest distance between corresponding vertices of face f of a and face f of b, allowing the
// writer to start a face at another of its vertices (same cyclic order: same orientation).
double face_distance(const indexed_mesh<double>& a, const indexed_mesh<double>& b, std::size_t f) {
    double best = std::numeric_limits<double>::infinity();
    for (int shift = 0; shift < 3; ++shift) {
        double worst = 0.0;
        for (int k = 0; k < 3; ++k) {
            const auto& pa = a.vertices[a.triangles[f][static_cast<std::size_t>(k)]];
            const auto& pb = b.vertices[b.triangles[f][static_cast<std::size_t>((k + shift) % 3)]];
            worst = std::max(worst, max_abs_component(pa - pb));
        }
        best = std::min(best, worst);
    }
    return best;
}

void write_text(const std::filesystem::path& p, const std::string& text) {
    std::ofstream(p) << text;
}

} // namespace

TEST_CASE("every mesh format round-trips through OpenMesh's writers", "[mesh][io]") {
    // Vertices of an icosphere are irrational: they test how many digits each format keeps.
    const auto original = make_icosphere<double>(2, dvec3(0.25, -1.5, 3.0), 1.75);
    const om_mesh om = to_openmesh(original);
    const auto dir = scratch_dir();
    const detail::mute_openmesh mute; // the writers log each file they write
    struct format {
        std::string file;
        bool binary;
    };
    const std::vector<format> formats = {{"round.off", false},       {"round.obj", false},
                                         {"round-ascii.ply", false}, {"round-binary.ply", true},
                                         {"round-ascii.stl", false}, {"round-binary.stl", true}};
    // Tolerance on each coordinate: OpenMesh 9's readers parse every format into 32-bit floats
    // (binary PLY and STL also store them), so a coordinate comes back as the float nearest to
    // it: within half a float ulp, 2^-24 |x| <= 5 * 2^-24 (about 3e-7) here, |x| < 5.
    const double tolerance = 5.0 * 0x1p-24;
    for (const auto& f : formats) {
        INFO(f.file);
        const auto path = dir / f.file;
        OpenMesh::IO::Options options;
        if (f.binary) options += OpenMesh::IO::Options::Binary;
        REQUIRE(OpenMesh::IO::write_mesh(om, path.string(), options, 17));
        const auto back = read_mesh_file(path);
        REQUIRE(back.triangles.size() == original.triangles.size());
        CHECK(back.dropped_faces == 0);
        double worst = 0.0;
        for (std::size_t i = 0; i < back.triangles.size(); ++i)
            worst = std::max(worst, face_distance(original, back, i));
        INFO("largest vertex error " << worst);
        CHECK(worst <= tolerance);
        // STL has no shared vertices; OpenMesh's reader merges equal positions, so the mesh
        // is closed again in every format.
        CHECK(mesh(back).report().closed);
    }
    std::filesystem::remove_all(dir);
}

TEST_CASE("unreadable mesh files fail with a message naming them", "[mesh][io]") {
    const auto dir = scratch_dir();
    const auto missing = dir / "missing.off";
    CHECK_THROWS_WITH(read_mesh_file(missing),
                      "cannot open mesh file '" + missing.string() + "': no such file");
    const auto unknown = dir / "mesh.xyz";
    write_text(unknown, "1 2 3\n");
    CHECK_THROWS_WITH(read_mesh_file(unknown),
                      "cannot read mesh file '" + unknown.string() +
                          "': unknown format '.xyz' (photon reads .off, .obj, .ply and .stl)");
    const auto garbage = dir / "garbage.ply";
    write_text(garbage, "this is not a mesh\n");
    CHECK_THROWS_WITH(read_mesh_file(garbage),
                      "cannot read mesh file '" + garbage.string() + "': not a valid ply file");
    CHECK_THROWS_AS(read_mesh_file(dir), mesh_read_error);
    std::filesystem::remove_all(dir);
}

TEST_CASE("the OFF reader keeps every face, splits polygons, and drops repeated vertices",
          "[mesh][io]") {
    const auto dir = scratch_dir();
    const auto path = dir / "faces.off";
    // A quad (two triangles), a triangle, a triangle naming vertex 0 twice (dropped), and a quad
    // with a repeated vertex (a triangle once the repeat is removed).
    write_text(path, "OFF\n5 4 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n"
                     "4 0 1 2 3\n3 0 1 4\n3 0 0 4\n4 1 2 2 4\n");
    const auto m = read_mesh_file(path);
    CHECK(m.vertices.size() == 5);
    CHECK(m.dropped_faces == 1);
    using tri = std::array<std::uint32_t, 3>;
    CHECK(m.triangles ==
          std::vector<tri>{tri{0, 1, 2}, tri{0, 2, 3}, tri{0, 1, 4}, tri{1, 2, 4}});
    std::filesystem::remove_all(dir);
}
