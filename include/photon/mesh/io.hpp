#pragma once
/// \file
/// Reading OFF, OBJ, PLY (ASCII and binary) and STL (ASCII and binary) files into vertices and
/// triangles: `read_mesh_file`. photon reads all four formats itself (mesh/read/), with the care
/// its scene reader takes: a bad file is a `mesh_read_error` naming the file, the line and column
/// in the text formats (the byte in binary ones), and what is wrong (a count the file does not
/// hold, a non-number, a non-finite coordinate, an index out of range, a truncated file), and
/// nothing is allocated that the file's own size does not justify (the file is read whole,
/// and every count a header announces is checked against the bytes after it before anything is
/// reserved). OpenMesh's readers, which photon used before, trust the file (each reader's header
/// says how they fail); they stay in openmesh_io.hpp, the oracle the tests hold ours to: good files
/// read to the same bits.
///
/// Conventions: polygons become triangle fans (v0, vi, vi+1) with repeated corners dropped (a face
/// left with fewer than three counts in `dropped_faces`); counter-clockwise faces face outward, as
/// the file gives them. Precision: coordinates are rounded to 32-bit floats as OpenMesh 9's
/// readers rounded them (even a PLY `double`), so a vertex comes back within 2^-24 of its
/// magnitude of what the file says. Meshes that must be exact are built in memory (`indexed_mesh`).
#include <photon/mesh/indexed_mesh.hpp>
#include <photon/mesh/read/error.hpp>
#include <photon/mesh/read/obj.hpp>
#include <photon/mesh/read/off.hpp>
#include <photon/mesh/read/ply.hpp>
#include <photon/mesh/read/stl.hpp>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <new>
#include <string>
#include <string_view>
#include <system_error>

namespace photon {

/// The mesh formats photon reads.
enum class mesh_format { off, obj, ply, stl };

/// Reads a mesh file's bytes (`name` is how errors name the file) in the given format.
/// Throws `mesh_read_error`; never crashes, hangs or over-allocates, whatever the bytes.
[[nodiscard]] inline indexed_mesh<double> read_mesh(std::string_view bytes, mesh_format format,
                                                    const std::string& name) {
    indexed_mesh<double> out;
    switch (format) {
    case mesh_format::off: detail::read_off(bytes, name, out); break;
    case mesh_format::obj: detail::read_obj(bytes, name, out); break;
    case mesh_format::ply: detail::read_ply(bytes, name, out); break;
    case mesh_format::stl: detail::read_stl(bytes, name, out); break;
    }
    return out;
}

/// Reads an OFF, OBJ, PLY or STL file (chosen by its extension, any case) into vertices and
/// triangles. Throws `mesh_read_error` when the file is missing, of another format, unreadable,
/// or bad (the error says where and why).
[[nodiscard]] inline indexed_mesh<double> read_mesh_file(const std::filesystem::path& path) {
    const std::string name = path.string();
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
        throw mesh_read_error("cannot open mesh file '" + name + "': no such file");
    if (!std::filesystem::is_regular_file(path, ec))
        throw mesh_read_error("cannot open mesh file '" + name + "': not a regular file");
    std::string ext = path.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    mesh_format format{};
    if (ext == ".off") format = mesh_format::off;
    else if (ext == ".obj") format = mesh_format::obj;
    else if (ext == ".ply") format = mesh_format::ply;
    else if (ext == ".stl") format = mesh_format::stl;
    else
        throw mesh_read_error("cannot read mesh file '" + name + "': unknown format '" + ext +
                              "' (photon reads .off, .obj, .ply and .stl)");
    // The whole file, in one allocation of its own size.
    const std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(name.c_str(), "rb"),
                                                              &std::fclose);
    if (!f) throw mesh_read_error("cannot open mesh file '" + name + "': cannot be opened");
    std::string bytes;
    const auto size = std::filesystem::file_size(path, ec);
    if (ec) throw mesh_read_error("cannot read mesh file '" + name + "': " + ec.message());
    try {
        bytes.resize(static_cast<std::size_t>(size));
    } catch (const std::bad_alloc&) {
        throw mesh_read_error("cannot read mesh file '" + name + "': its " + std::to_string(size) +
                              " bytes do not fit in memory");
    }
    const std::size_t got = std::fread(bytes.data(), 1, bytes.size(), f.get());
    if (got != bytes.size() || std::ferror(f.get()))
        throw mesh_read_error("cannot read mesh file '" + name + "': read " + std::to_string(got) +
                              " of its " + std::to_string(bytes.size()) + " bytes");
    return read_mesh(bytes, format, name);
}

} // namespace photon
