// Mesh files: every format written with OpenMesh's writers reads back as the same triangles, and
// photon's readers read every good file to the same bits as OpenMesh's readers (the oracle:
// photon read mesh files with them before); broken files fail with a message that names them
// (test_bad_files.cpp has every kind of bad file).
#include "support.hpp"

#include <photon/mesh/openmesh_io.hpp>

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
        bool big_endian = false;
    };
    const std::vector<format> formats = {
        {"round.off", false},        {"round.obj", false},        {"round-ascii.ply", false},
        {"round-binary.ply", true},  {"round-big.ply", true, true}, {"round-ascii.stl", false},
        {"round-binary.stl", true}};
    // Tolerance on each coordinate: OpenMesh 9's readers parse every format into 32-bit floats
    // (binary PLY and STL also store them), so a coordinate comes back as the float nearest to
    // it: within half a float ulp, 2^-24 |x| <= 5 * 2^-24 (about 3e-7) here, |x| < 5.
    const double tolerance = 5.0 * 0x1p-24;
    for (const auto& f : formats) {
        INFO(f.file);
        const auto path = dir / f.file;
        OpenMesh::IO::Options options;
        if (f.binary) options += OpenMesh::IO::Options::Binary;
        if (f.big_endian) options += OpenMesh::IO::Options::MSB;
        REQUIRE(OpenMesh::IO::write_mesh(om, path.string(), options, 17));
        const auto back = read_mesh_file(path);
        REQUIRE(back.triangles.size() == original.triangles.size());
        CHECK(back.dropped_faces == 0);
        double worst = 0.0;
        for (std::size_t i = 0; i < back.triangles.size(); ++i)
            worst = std::max(worst, face_distance(original, back, i));
        INFO("largest vertex error " << worst);
        CHECK(worst <= tolerance);
        // The same bits as OpenMesh's reader: photon's readers replace it.
        const auto theirs = read_mesh_file_with_openmesh(path);
        CHECK(back.vertices == theirs.vertices);
        CHECK(back.triangles == theirs.triangles);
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
                      garbage.string() + ":1:1: expected 'ply' alone on the first line, found 'this'");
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

namespace {

// Reads a file with photon's reader and with OpenMesh's, and checks they agree to the bit.
void check_same_as_openmesh(const std::filesystem::path& path, bool same_dropped = true) {
    INFO(path.string());
    const auto ours = read_mesh_file(path);
    const auto theirs = read_mesh_file_with_openmesh(path);
    CHECK(ours.vertices.size() == theirs.vertices.size());
    CHECK(ours.vertices == theirs.vertices);
    CHECK(ours.triangles == theirs.triangles);
    if (same_dropped) CHECK(ours.dropped_faces == theirs.dropped_faces);
}

} // namespace

TEST_CASE("good files read to the same bits as with OpenMesh's readers", "[mesh][io]") {
    const auto dir = scratch_dir();
    // Variants each format allows, with coordinates that are not floats (0.1, 1/3, 1e-3...) so
    // that the rounding is tested too.
    const std::string v8 = "0.1 0.2 0.3\n1.3333333333333333 -0.5 1e-3\n2.5e+1 1 1\n-0 1 0.7\n"
                           "3.14159265358979 2.71828182845904 1.41421356237309\n0 0 1\n"
                           "1 0 1\n0.999999999 1.000000001 16777217\n";
    // OFF: plain; with colours and normals (COFF, NOFF); polygons, repeats, a face of two.
    write_text(dir / "plain.off", "OFF\n8 4 0\n" + v8 +
                                      "3 0 1 2\n4 2 3 4 5\n3 5 6 7\n5 0 2 4 6 7\n");
    std::string coff = "COFF\n8 3 0\n";
    {
        std::istringstream lines(v8);
        for (std::string line; std::getline(lines, line);) coff += line + " 255 0 0 255\n";
    }
    write_text(dir / "colour.off", coff + "3 0 1 2\n3 3 4 5\n3 5 6 7\n");
    std::string noff = "NOFF\n8 2 0\n";
    {
        std::istringstream lines(v8);
        for (std::string line; std::getline(lines, line);) noff += line + " 0 0 1\n";
    }
    write_text(dir / "normals.off", noff + "3 0 1 2\n3 3 4 5\n");
    write_text(dir / "repeats.off", "OFF\n8 3 0\n" + v8 + "3 0 0 1\n4 1 2 2 3\n2 4 5\n");
    write_text(dir / "crlf.off", "OFF\r\n4 2 0\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n0 0 1\r\n"
                                 "3 0 1 2\r\n3 0 2 3\r\n");
    // OBJ: corners with texture and normal indices, negative indices, a face before a vertex it
    // names, statements photon skips, repeated corners (removed, then fanned).
    std::string obj = "# comment\nmtllib none.mtl\no thing\ng part\ns 1\nusemtl red\n";
    {
        std::istringstream lines(v8);
        int k = 0;
        for (std::string line; std::getline(lines, line); ++k) {
            obj += "v " + line + "\n";
            if (k == 5) obj += "f 1/1/1 2/1/1 3//1\nf -1 -2 -3 -4\nf 1 2 8\n";
        }
    }
    obj += "vt 0 0\nvn 0 0 1\nf 4 5 6 7\nf 1 2 1 3\nf 1 1 2\n";
    write_text(dir / "mixed.obj", obj);
    // PLY ASCII: extra properties and elements, double and int coordinates, other list types.
    const std::string extra_ply =
        "ply\nformat ascii 1.0\ncomment made by hand\nobj_info nothing\n"
        "element vertex 8\nproperty double x\nproperty float nx\nproperty double y\n"
        "property double z\nproperty uchar red\nelement face 3\n"
        "property list uchar int vertex_indices\nproperty int flags\n"
        "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n" +
        [&] {
            std::string out;
            std::istringstream lines(v8);
            for (std::string x, y, z; lines >> x >> y >> z;)
                out += x + " 0.5 " + y + " " + z + " 200\n";
            return out;
        }() +
        "3 0 1 2 7\n4 2 3 4 5 0\n3 5 6 7 1\n0 1\n";
    write_text(dir / "extra.ply", extra_ply);
    // OpenMesh reads no list of type ushort uint: the same file with one, held to the file above.
    std::string ushort_ply = extra_ply;
    ushort_ply.replace(ushort_ply.find("list uchar int"), 14, "list ushort uint");
    write_text(dir / "ushort.ply", ushort_ply);
    write_text(dir / "ints.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty int x\n"
                                 "property short y\nproperty uchar z\nelement face 1\n"
                                 "property list uchar int vertex_index\nend_header\n"
                                 "-7 300 255\n16777217 -32768 0\n0 1 2\n3 0 1 2\n");
    // STL ASCII in capitals, two solids.
    write_text(dir / "capitals.stl",
               "SOLID a\nFACET NORMAL 0 0 1\nOUTER LOOP\nVERTEX 0 0 0\nVERTEX 1 0 0\n"
               "VERTEX 0 1 0\nENDLOOP\nENDFACET\nENDSOLID a\nsolid b\nfacet normal 0 0 0\n"
               "outer loop\nvertex 0.1 0.2 0.3\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"
               "endsolid\n");
    for (const char* f : {"plain.off", "colour.off", "normals.off", "repeats.off", "crlf.off",
                          "extra.ply", "ints.ply"})
        check_same_as_openmesh(dir / f);
    {
        const auto ours = read_mesh_file(dir / "ushort.ply");
        const auto theirs = read_mesh_file_with_openmesh(dir / "extra.ply");
        CHECK(ours.vertices == theirs.vertices);
        CHECK(ours.triangles == theirs.triangles);
    }
    // OpenMesh's OBJ and STL readers drop a face with repeated corners before photon's importer
    // saw it: the same triangles, and ours counts the face it dropped.
    check_same_as_openmesh(dir / "mixed.obj", false);
    check_same_as_openmesh(dir / "capitals.stl", false);
    CHECK(read_mesh_file(dir / "mixed.obj").dropped_faces == 1);
    // The repository's icosphere (the mesh scenes' glass ball), and libcgal-demo's meshes.
    check_same_as_openmesh(std::string(PHOTON_TEST_DATA_DIR) + "/meshes/icosphere-3.off");
    for (const char* name : {"sphere.off", "cactus.off"}) {
        const auto path = std::filesystem::path(PHOTON_CGAL_MESHES_DIR) / name;
        if (std::filesystem::exists(path)) check_same_as_openmesh(path);
        else WARN("skipped: " << path.string() << " is absent");
    }
    std::filesystem::remove_all(dir);
}

TEST_CASE("files OpenMesh's readers misread are read right, or refused", "[mesh][io]") {
    // Why photon reads the formats itself: what OpenMesh's readers make of two broken files.
    const auto dir = scratch_dir();
    // An OBJ vertex that is not a number: OpenMesh skips it, so face 1 2 3 names the wrong third
    // vertex, silently. Ours names the line.
    write_text(dir / "word.obj", "v 0 0 0\nv 1 0 0\nv 0 one 0\nv 5 5 5\nf 1 2 3\n");
    const auto theirs = read_mesh_file_with_openmesh(dir / "word.obj");
    REQUIRE(theirs.vertices.size() == 3);
    CHECK(theirs.vertices[2] == dvec3(5, 5, 5));
    CHECK_THROWS_WITH(read_mesh_file(dir / "word.obj"),
                      (dir / "word.obj").string() +
                          ":3:5: expected a coordinate, found 'one' (not a number)");
    // An OFF face with a colour but no C in the header: OpenMesh reads the colour as the next
    // face; ours reads it as the colour the format allows after the indices.
    write_text(dir / "face-colour.off",
               "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2 1 0 0\n3 0 2 3 0 1 0\n");
    using tri = std::array<std::uint32_t, 3>;
    CHECK(read_mesh_file(dir / "face-colour.off").triangles == std::vector<tri>{{0, 1, 2}, {0, 2, 3}});
    CHECK(read_mesh_file_with_openmesh(dir / "face-colour.off").triangles !=
          std::vector<tri>{{0, 1, 2}, {0, 2, 3}});
    std::filesystem::remove_all(dir);
}
