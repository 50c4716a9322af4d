// photon-shoot on a scene whose mesh file is bad, in each format: exit status 2, the scene's mesh
// block and the mesh file's line (or byte) and fault on stderr, and nothing written.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace {
std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Little-endian bytes of values, for the binary formats.
template <class... T>
std::string bytes_of(T... values) {
    std::string out;
    ((out.append(reinterpret_cast<const char*>(&values), sizeof(values))), ...);
    return out;
}
} // namespace

TEST_CASE("photon-shoot: a bad mesh file exits 2, names the file and the fault, writes nothing",
          "[photon-shoot][mesh]") {
    const fs::path dir = fs::temp_directory_path() / "photon-shoot-test-bad-mesh";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string ply_header = "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
                                   "property float x\nproperty float y\nproperty float z\n"
                                   "element face 1\nproperty list uchar int vertex_indices\n"
                                   "end_header\n";
    struct bad_file {
        std::string name, bytes, message;
    };
    const std::vector<bad_file> files = {
        {"huge.off", "OFF\n1000000000000 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
         ":2:1: the header announces 1000000000000 vertices and 1 face, more than the 27 bytes "
         "after it can hold"},
        {"nan.off", "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n",
         ":4:3: the coordinate 'nan' is not finite"},
        {"index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n",
         ":4:7: vertex index 4 is out of range: the file has 3 vertices (1 to 3)"},
        {"word.ply",
         "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
         "property float z\nend_header\n0 0 0\n1 0 0\n0 one 0\n",
         ":10:3: expected a coordinate, found 'one' (not a number)"},
        {"truncated.ply",
         ply_header + bytes_of(0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f) + '\3' + bytes_of(0, 1),
         ": the file ends in face 1 of 1 (byte " + std::to_string(ply_header.size() + 37) +
             " of " + std::to_string(ply_header.size() + 45) + "): truncated"},
        {"nan.stl",
         "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 nan\nvertex 0 1 0\n"
         "endloop\nendfacet\nendsolid s\n",
         ":5:12: the coordinate 'nan' is not finite"},
        {"truncated.stl", std::string(80, '\0') + bytes_of(2u) + std::string(60, '\0'),
         ": a binary STL file whose header announces 2 triangles (84 + 50 * 2 = 184 bytes), but "
         "the file has 144 bytes (truncated, or not an STL file)"}};
    for (const auto& f : files) {
        INFO(f.name);
        std::ofstream(dir / f.name, std::ios::binary) << f.bytes;
        std::ofstream(dir / "scene.txt")
            << "camera cam { pixeldim 64 48 worlddim 8 6 viewpoint 0 0 6 }\n"
               "light above { location 0 5 0 emissivity 1 1 1 }\n"
               "material glass { alpha 0.9 ior 1.5 }\n"
               "mesh ball { material glass file " << f.name << " }\n";
        const std::string command = std::string(PHOTON_SHOOT) + " " + (dir / "scene.txt").string() +
                                    " --caustic 100 --global 100 --out " + (dir / "out").string() +
                                    " >" + (dir / "stdout").string() + " 2>" +
                                    (dir / "stderr").string();
        const int raw = std::system(command.c_str());
        CHECK(WIFEXITED(raw));
        CHECK(WEXITSTATUS(raw) == 2);
        const std::string err = slurp(dir / "stderr");
        CHECK_THAT(err, Catch::Contains((dir / "scene.txt").string() + ":4:1: mesh 'ball': "));
        CHECK_THAT(err, Catch::Contains(f.name + f.message));
        CHECK_FALSE(fs::exists(dir / "out"));
    }
    fs::remove_all(dir);
}
