// Bad mesh files, each kind in each format (OFF, OBJ, PLY ASCII and binary, STL ASCII and binary):
// a mesh_read_error with the exact message, FILE:LINE:COLUMN where the format has lines (the byte
// where it has not), and a header's counts refused before anything is sized by them.
#include "support.hpp"

#include <cstring>
#include <fstream>
#include <limits>
#include <unistd.h>

using namespace photon;

namespace {

// The message read_mesh_file throws, or "no error".
std::string error_of(const std::filesystem::path& p) {
    try {
        (void)read_mesh_file(p);
    } catch (const mesh_read_error& e) {
        return e.what();
    }
    return "no error";
}

// Little-endian bytes of values, for the binary formats.
template <class... T>
std::string bytes_of(T... values) {
    std::string out;
    ((out.append(reinterpret_cast<const char*>(&values), sizeof(values))), ...);
    return out;
}

const std::string three_vertices = "0 0 0\n1 0 0\n0 1 0\n";

} // namespace

TEST_CASE("bad OFF files: the message names the file, the line and column, and the fault",
          "[mesh][io][bad]") {
    const test::scratch_dir s("photon-test-bad-");
    const auto check = [&](const std::string& name, const std::string& text,
                           const std::string& expected) {
        const auto p = s.write(name, text);
        INFO(name);
        CHECK(error_of(p) == p.string() + expected);
    };
    // Counts the file does not hold: caught at the header, or where the file ends.
    check("huge.off", "OFF\n1000000000000 1 0\n" + three_vertices + "3 0 1 2\n",
          ":2:1: the header announces 1000000000000 vertices and 1 face, more than the 27 bytes "
          "after it can hold");
    check("many-faces.off", "OFF\n3 1000000 0\n" + three_vertices + "3 0 1 2\n",
          ":2:1: the header announces 3 vertices and 1000000 faces, more than the 27 bytes after "
          "it can hold");
    check("ends.off", "OFF\n3 2 0\n" + three_vertices + "3 0 1 2\n",
          ":7:1: the file ends after 1 of the 2 faces its header announces");
    check("ends-in-vertices.off", "OFF\n3 0 0\n0.000000 0.000000 0.000000\n",
          ":4:1: the file ends after 1 of the 3 vertices its header announces");
    check("trailing.off", "OFF\n3 1 0\n" + three_vertices + "3 0 1 2\n3 0 1 2\n",
          ":7:1: expected the end of the file after the 1 face the header announces, found '3'");
    check("no-face-count.off", "OFF\n3\n" + three_vertices,
          ":2:2: expected the face count, found the end of the line");
    check("short-face.off", "OFF\n3 1 0\n" + three_vertices + "3 0 1\n",
          ":6:6: the face announces 3 vertices, but its line ends after 2");
    // A non-number, a non-finite coordinate, one beyond float's range.
    check("word.off", "OFF\n3 1 0\n0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n",
          ":4:3: expected a coordinate, found 'x' (not a number)");
    check("nan.off", "OFF\n3 1 0\nnan 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
          ":3:1: the coordinate 'nan' is not finite");
    check("inf.off", "OFF\n3 1 0\n0 0 0\n1 0 -inf\n0 1 0\n3 0 1 2\n",
          ":4:5: the coordinate '-inf' is not finite");
    check("big.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1e39 0\n3 0 1 2\n",
          ":5:3: the coordinate '1e39' is beyond a float's range (+-3.4e38)");
    check("colour-word.off", "OFF\n3 1 0\n0 0 0 red\n1 0 0\n0 1 0\n3 0 1 2\n",
          ":3:7: expected a number (a normal, colour or texture coordinate) or the end of the line, "
          "found 'red'");
    // Indices out of range.
    check("index.off", "OFF\n3 1 0\n" + three_vertices + "3 0 1 3\n",
          ":6:7: vertex index 3 is out of range: the file has 3 vertices (0 to 2)");
    check("negative.off", "OFF\n3 1 0\n" + three_vertices + "3 0 -1 2\n",
          ":6:5: vertex index -1 is out of range: the file has 3 vertices (0 to 2)");
    check("fraction.off", "OFF\n3 1 0\n" + three_vertices + "3 0 1.5 2\n",
          ":6:5: expected a vertex index, found '1.5' (not an integer)");
    // Not OFF, or a variant photon does not read.
    check("empty.off", "", ": the file is empty (expected 'OFF')");
    check("header.off", "OFX\n3 1 0\n" + three_vertices + "3 0 1 2\n",
          ":1:1: expected 'OFF' (or COFF, NOFF, STOFF...) as the first word, found 'OFX'");
    check("binary.off", "OFF BINARY\n", ":1:5: binary OFF is not supported (write it as ASCII OFF)");
    check("4d.off", "4OFF\n", ":1:1: '4OFF' (vertices of more than three coordinates) is not "
                              "supported");
}

TEST_CASE("a mesh_read_error carries the file, line and column", "[mesh][io][bad]") {
    const test::scratch_dir s("photon-test-bad-");
    const auto p = s.write("nan.off", "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n");
    try {
        (void)read_mesh_file(p);
        FAIL("no error");
    } catch (const mesh_read_error& e) {
        CHECK(e.file() == p.string());
        CHECK(e.line() == 4);
        CHECK(e.column() == 3);
    }
    const auto b = s.write("short.stl", std::string(80, '\0') + bytes_of(3u));
    try {
        (void)read_mesh_file(b);
        FAIL("no error");
    } catch (const mesh_read_error& e) {
        CHECK(e.file() == b.string());
        CHECK(e.line() == 0); // binary: the message names the size instead
    }
}

TEST_CASE("bad OBJ files: the message names the file, the line and column, and the fault",
          "[mesh][io][bad]") {
    const test::scratch_dir s("photon-test-bad-");
    const auto check = [&](const std::string& name, const std::string& text,
                           const std::string& expected) {
        const auto p = s.write(name, text);
        INFO(name);
        CHECK(error_of(p) == p.string() + expected);
    };
    check("word.obj", "v 0 0 0\nv 1 zero 0\nv 0 1 0\nf 1 2 3\n",
          ":2:5: expected a coordinate, found 'zero' (not a number)");
    check("missing.obj", "v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n",
          ":2:6: expected a coordinate, found the end of the line");
    check("nan.obj", "v 0 0 0\nv 1 0 0\nv 0 -nan 0\nf 1 2 3\n",
          ":3:5: the coordinate '-nan' is not finite");
    check("big.obj", "v 0 0 0\nv 1 0 0\nv 0 1 4e38\nf 1 2 3\n",
          ":3:7: the coordinate '4e38' is beyond a float's range (+-3.4e38)");
    check("index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n",
          ":4:7: vertex index 4 is out of range: the file has 3 vertices (1 to 3)");
    check("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n",
          ":4:3: vertex index 0: OBJ counts vertices from 1");
    // A negative index counts back from the vertices before the face, not from the file's end.
    check("back.obj", "v 0 0 0\nv 1 0 0\nf 1 2 -3\nv 0 1 0\n",
          ":3:7: vertex index -3 is out of range: 2 vertices come before this face");
    check("corner.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/x 2 3\n",
          ":4:3: expected a face corner (v, v/vt, v/vt/vn or v//vn), found '1/x'");
    check("four-parts.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3/1/1/1\n",
          ":4:7: expected a face corner (v, v/vt, v/vt/vn or v//vn), found '3/1/1/1'");
}

TEST_CASE("bad ASCII PLY files: the message names the file, the line and column, and the fault",
          "[mesh][io][bad]") {
    const test::scratch_dir s("photon-test-bad-");
    const auto check = [&](const std::string& name, const std::string& text,
                           const std::string& expected) {
        const auto p = s.write(name, text);
        INFO(name);
        CHECK(error_of(p) == p.string() + expected);
    };
    const std::string header = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                               "property float y\nproperty float z\nelement face 1\n"
                               "property list uchar int vertex_indices\nend_header\n";
    auto with_count = [&](const std::string& count) {
        std::string h = header;
        h.replace(h.find("vertex 3"), 8, "vertex " + count);
        return h;
    };
    // Counts: a header claim no file of this size holds; a file that ends early; one that goes on.
    check("huge.ply", with_count("1000000000000") + three_vertices + "3 0 1 2\n",
          ":3:1: the header announces 1000000000000 vertex elements, more than the 26 bytes after "
          "it can hold");
    check("ends.ply", header + "0.000000 0.000000 0.000000\n1.000000 0.000000 0.000000\n",
          ":12:1: the file ends after 2 of the 3 vertex elements its header announces");
    check("trailing.ply", header + three_vertices + "3 0 1 2\n0\n",
          ":14:1: expected the end of the file after the last element, found '0'");
    check("short.ply", header + three_vertices + "3 0 1\n",
          ":13:6: expected item 3 of list 'vertex_indices' of face 1 of 1, found the end of the "
          "line");
    check("long.ply", header + "0 0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
          ":10:7: expected the end of vertex 1 of 3's line (3 properties), found '0'");
    // Non-numbers, non-finite coordinates, indices out of range.
    check("word.ply", header + "0 0 0\n1 0 0\n0 one 0\n3 0 1 2\n",
          ":12:3: expected a coordinate, found 'one' (not a number)");
    check("nan.ply", header + "0 0 0\n1 0 0\n0 1 NaN\n3 0 1 2\n",
          ":12:5: the coordinate 'NaN' is not finite");
    check("index.ply", header + three_vertices + "3 0 1 7\n",
          ":13:7: face 1 of 1: vertex index 7 is out of range: the file has 3 vertices (0 to 2)");
    check("index-word.ply", header + three_vertices + "3 0 1 two\n",
          ":13:7: expected an integer (item 3 of list 'vertex_indices' of face 1 of 1), found "
          "'two'");
    // Headers that are not PLY, or not a mesh photon can read.
    check("magic.ply", "this is not a mesh\n",
          ":1:1: expected 'ply' alone on the first line, found 'this'");
    check("format.ply", "ply\nformat nonsense\n",
          ":2:8: expected ascii, binary_little_endian or binary_big_endian, found 'nonsense'");
    check("no-end.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n",
          ":5:1: the file ends in its header (no 'end_header' line)");
    std::string no_z = header;
    no_z.erase(no_z.find("property float z\n"), 17);
    check("no-z.ply", no_z + "0 0\n1 0\n0 1\n3 0 1 2\n", ":3:1: element 'vertex' has no scalar "
                                                         "property 'z'");
    check("type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty real x\n",
          ":4:10: expected a PLY type (char, uchar, short, ushort, int, uint, float, double, or "
          "int8 ... float64), found 'real'");
    check("no-property.ply", "ply\nformat ascii 1.0\nelement vertex 1000000\nend_header\n",
          ":3:1: element 'vertex' has no properties");
}

TEST_CASE("bad binary PLY files: the message names the file, the byte and the fault",
          "[mesh][io][bad]") {
    const test::scratch_dir s("photon-test-bad-");
    const std::string header = "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
                               "property float x\nproperty float y\nproperty float z\n"
                               "element face 1\nproperty list uchar int vertex_indices\n"
                               "end_header\n";
    const std::string vertices = bytes_of(0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f);
    const std::size_t data = header.size(); // the first data byte
    const auto check = [&](const std::string& name, const std::string& bytes,
                           const std::string& expected) {
        const auto p = s.write(name, bytes);
        INFO(name);
        CHECK(error_of(p) == p.string() + expected);
    };
    // Truncated: the header's counts fit the file's size, the last list does not.
    check("truncated.ply", header + vertices + '\3' + bytes_of(0, 1),
          ": the file ends in face 1 of 1 (byte " + std::to_string(data + 37) + " of " +
              std::to_string(data + 45) + "): truncated");
    std::string many = header;
    many.replace(many.find("vertex 3"), 8, "vertex 1000");
    check("huge.ply", many + vertices + '\3' + bytes_of(0, 1, 2),
          ":3:1: the header announces 1000 vertex elements, more than the 49 bytes after it can "
          "hold");
    check("extra.ply", header + vertices + '\3' + bytes_of(0, 1, 2) + std::string(2, '\0'),
          ": 2 bytes after the last element (from byte " + std::to_string(data + 49) +
              "): the header's counts do not match the file");
    // A NaN y in the second vertex: bytes 12 + 4 into the data.
    check("nan.ply",
          header + bytes_of(0.f, 0.f, 0.f, 1.f, std::numeric_limits<float>::quiet_NaN(), 0.f, 0.f,
                            1.f, 0.f) +
              '\3' + bytes_of(0, 1, 2),
          ": vertex 2 of 3 (byte " + std::to_string(data + 16) +
              "): the coordinate y is not finite (or beyond a float's range)");
    // A double beyond float's range: not finite once narrowed, as OpenMesh would have stored it.
    std::string doubles = header;
    for (const char* axis : {"x\n", "y\n", "z\n"})
        doubles.replace(doubles.find(std::string("float ") + axis), 6, "double ");
    check("big.ply",
          doubles + bytes_of(0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 1e300) + '\3' +
              bytes_of(0, 1, 2),
          ": vertex 3 of 3 (byte " + std::to_string(doubles.size() + 64) +
              "): the coordinate z is not finite (or beyond a float's range)");
    check("index.ply", header + vertices + '\3' + bytes_of(0, 1, -2),
          ": face 1 of 1 (byte " + std::to_string(data + 45) +
              "): vertex index -2 is out of range: the file has 3 vertices (0 to 2)");
    const std::string faces_only = "ply\nformat binary_little_endian 1.0\nelement face 1\n"
                                   "property list int int vertex_indices\nend_header\n";
    check("length.ply", faces_only + bytes_of(-1),
          ": face 1 of 1 (byte " + std::to_string(faces_only.size()) +
              "): list 'vertex_indices' has a negative length");
}

TEST_CASE("bad STL files: the message names the file, the line (or byte) and the fault",
          "[mesh][io][bad]") {
    const test::scratch_dir s("photon-test-bad-");
    const auto check = [&](const std::string& name, const std::string& bytes,
                           const std::string& expected) {
        const auto p = s.write(name, bytes);
        INFO(name);
        CHECK(error_of(p) == p.string() + expected);
    };
    const std::string facet = "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n"
                              "  vertex 0 1 0\n endloop\nendfacet\n";
    const auto edit = [&](const std::string& from, const std::string& to) {
        std::string f = facet;
        f.replace(f.find(from), from.size(), to);
        return "solid s\n" + f + "endsolid s\n";
    };
    // ASCII: a non-number, a non-finite coordinate, a wrong word, a file that ends early.
    check("word.stl", edit("vertex 1 0 0", "vertex 1 O 0"),
          ":5:12: expected a coordinate, found 'O' (not a number)");
    check("nan.stl", edit("vertex 1 0 0", "vertex 1 nan 0"), ":5:12: the coordinate 'nan' is not finite");
    check("keyword.stl", edit("vertex 1 0 0", "vertx 1 0 0"), ":5:3: expected 'vertex', found 'vertx'");
    check("loop.stl", edit("outer loop", "outer space"),
          ":3:8: expected 'loop' after 'outer', found 'space'");
    check("no-end.stl", "solid s\n" + facet,
          ":9:1: the file ends after 1 facet (expected 'facet' or 'endsolid')");
    check("cut.stl", "solid s\n" + facet.substr(0, 48),
          ":5:3: the file ends in facet 1 (expected 'vertex')");
    // Binary: truncated (the size does not match the count), non-finite, too small for either.
    const std::string triangle = bytes_of(0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f) +
                                 std::string(2, '\0');
    check("truncated.stl", std::string(80, '\0') + bytes_of(2u) + triangle + triangle.substr(0, 10),
          ": a binary STL file whose header announces 2 triangles (84 + 50 * 2 = 184 bytes), but "
          "the file has 144 bytes (truncated, or not an STL file)");
    // A binary header that starts with "solid" (some exporters write one) is still binary.
    check("solid-header.stl",
          "solid made by a binary exporter" + std::string(49, '\0') + bytes_of(2u) + triangle,
          ": a binary STL file whose header announces 2 triangles (84 + 50 * 2 = 184 bytes), but "
          "the file has 134 bytes (truncated, or not an STL file)");
    check("inf.stl",
          std::string(80, '\0') + bytes_of(1u) +
              bytes_of(0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, std::numeric_limits<float>::infinity(),
                       0.f, 1.f, 0.f) +
              std::string(2, '\0'),
          ": triangle 1 of 1 (byte 116): a non-finite coordinate");
    check("small.stl", "hello",
          ": neither an ASCII STL file (its first word is not 'solid') nor a binary one (5 bytes, "
          "less than the 84 of a binary header)");
}

TEST_CASE("a header's counts are checked before anything is reserved", "[mesh][io][bad]") {
    // Headers that claim 10^12 vertices (OFF, ASCII and binary PLY) or 2^32 - 1 triangles
    // (binary STL) in files of a few dozen bytes: refused at the header, before a vector is sized
    // by the claim (OpenMesh's readers reserve it: std::bad_alloc). The fuzz target holds every
    // input to -malloc_limit_mb=256 (tests/fuzz/run), and the seeds include these files; a
    // replaced operator new to measure the largest allocation here would fight ASan's.
    const test::scratch_dir s("photon-test-bad-");
    struct bad_file {
        std::string name, bytes, message;
    };
    const std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\n"
                            "property float x\nproperty float y\nproperty float z\nend_header\n";
    const std::vector<bad_file> files = {
        {"huge.off", "OFF\n1000000000000 1000000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
         ":2:1: the header announces 1000000000000 vertices and 1000000000000 faces, more than the "
         "27 bytes after it can hold"},
        {"huge.ply", ply + std::string(36, '\0'),
         ":3:1: the header announces 1000000000000 vertex elements, more than the 36 bytes after "
         "it can hold"},
        {"huge-ascii.ply", "ply\nformat ascii 1.0\nelement face 1000000000000\n"
                           "property list uchar int vertex_indices\nend_header\n3 0 1 2\n",
         ":3:1: the header announces 1000000000000 face elements, more than the 8 bytes after it "
         "can hold"},
        {"huge.stl", std::string(80, '\0') + bytes_of(0xffffffffu) + std::string(50, '\0'),
         ": a binary STL file whose header announces 4294967295 triangles (84 + 50 * 4294967295 = "
         "214748364834 bytes), but the file has 134 bytes (truncated, or not an STL file)"}};
    for (const auto& f : files) {
        const auto p = s.write(f.name, f.bytes);
        INFO(f.name);
        CHECK(error_of(p) == p.string() + f.message);
    }
}
