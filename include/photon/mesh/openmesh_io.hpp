#pragma once
/// \file
/// Reading OFF, OBJ, PLY and STL files with OpenMesh's readers: how photon read mesh files before
/// it read them itself (io.hpp), kept as the oracle its tests compare against, for good files,
/// and for the formats only OpenMesh reads (.om). It trusts the file: a header's counts are
/// reserved as given, numbers that do not parse are skipped (see io.hpp and mesh/read/ for what
/// each OpenMesh reader does with a bad file). This header is the only one in photon that
/// includes OpenMesh (link `photon::openmesh`).
///
/// The readers feed a small importer of our own rather than an OpenMesh mesh: a halfedge mesh
/// refuses faces that would make it non-manifold and faces that repeat a vertex, and it does so
/// silently once OpenMesh's log is off. Ours keeps every face as the file gives it, splits
/// polygons into triangle fans (v0, vi, vi+1), as OpenMesh's TriMesh does (right for the convex
/// polygons mesh files hold), and counts the faces with fewer than three distinct vertices.
///
/// Precision: OpenMesh 9's OFF, OBJ, PLY and STL readers parse coordinates into 32-bit floats
/// (even a PLY `property double`), so a vertex comes back within 2^-24 of its magnitude of what
/// the file says. Meshes that must be exact are built in memory (`indexed_mesh`).
#include <photon/mesh/indexed_mesh.hpp>
#include <photon/mesh/read/error.hpp>

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <cctype>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace photon {

namespace detail {

/// Receives what an OpenMesh reader reads: positions and faces, nothing else.
class indexed_importer final : public OpenMesh::IO::BaseImporter {
public:
    explicit indexed_importer(indexed_mesh<double>& out) : out_(out) {}

    OpenMesh::VertexHandle add_vertex(const OpenMesh::Vec3f& p) override {
        return add_vertex(OpenMesh::Vec3d(p[0], p[1], p[2]));
    }
    OpenMesh::VertexHandle add_vertex(const OpenMesh::Vec3d& p) override {
        out_.vertices.emplace_back(p[0], p[1], p[2]);
        return OpenMesh::VertexHandle(static_cast<int>(out_.vertices.size() - 1));
    }
    OpenMesh::VertexHandle add_vertex() override { return add_vertex(OpenMesh::Vec3d(0, 0, 0)); }
    void set_point(OpenMesh::VertexHandle v, const OpenMesh::Vec3f& p) override {
        if (valid(v)) out_.vertices[static_cast<std::size_t>(v.idx())] = dvec3(p[0], p[1], p[2]);
    }

    OpenMesh::FaceHandle add_face(const VHandles& face) override {
        ++faces_;
        for (const auto v : face)
            if (!valid(v)) {
                ++invalid_faces_;
                return OpenMesh::FaceHandle();
            }
        // Drop repeated vertices that follow each other (cyclically), then fan.
        indices_.clear();
        for (const auto v : face) {
            const auto i = static_cast<std::uint32_t>(v.idx());
            if (indices_.empty() || indices_.back() != i) indices_.push_back(i);
        }
        while (indices_.size() > 1 && indices_.back() == indices_.front()) indices_.pop_back();
        if (indices_.size() < 3) {
            ++out_.dropped_faces;
            return OpenMesh::FaceHandle();
        }
        for (std::size_t k = 1; k + 1 < indices_.size(); ++k)
            out_.triangles.push_back({indices_[0], indices_[k], indices_[k + 1]});
        return OpenMesh::FaceHandle(static_cast<int>(faces_ - 1));
    }

    /// Faces naming a vertex the file does not have.
    [[nodiscard]] std::size_t invalid_faces() const noexcept { return invalid_faces_; }

    // Everything else the readers may hand over (normals, colours, texture coordinates, the
    // halfedge structure of .om files) is not needed for intersection: ignored.
    OpenMesh::HalfedgeHandle add_edge(OpenMesh::VertexHandle, OpenMesh::VertexHandle) override {
        return OpenMesh::HalfedgeHandle();
    }
    OpenMesh::FaceHandle add_face(OpenMesh::HalfedgeHandle) override {
        return OpenMesh::FaceHandle();
    }
    void add_face_texcoords(OpenMesh::FaceHandle, OpenMesh::VertexHandle,
                            const std::vector<OpenMesh::Vec2f>&) override {}
    void add_face_texcoords(OpenMesh::FaceHandle, OpenMesh::VertexHandle,
                            const std::vector<OpenMesh::Vec3f>&) override {}
    void set_face_texindex(OpenMesh::FaceHandle, int) override {}
    void set_halfedge(OpenMesh::VertexHandle, OpenMesh::HalfedgeHandle) override {}
    void set_normal(OpenMesh::VertexHandle, const OpenMesh::Vec3f&) override {}
    void set_normal(OpenMesh::VertexHandle, const OpenMesh::Vec3d&) override {}
    void set_color(OpenMesh::VertexHandle, const OpenMesh::Vec3uc&) override {}
    void set_color(OpenMesh::VertexHandle, const OpenMesh::Vec4uc&) override {}
    void set_color(OpenMesh::VertexHandle, const OpenMesh::Vec3f&) override {}
    void set_color(OpenMesh::VertexHandle, const OpenMesh::Vec4f&) override {}
    void set_texcoord(OpenMesh::VertexHandle, const OpenMesh::Vec2f&) override {}
    void set_status(OpenMesh::VertexHandle, const OpenMesh::Attributes::StatusInfo&) override {}
    void set_next(OpenMesh::HalfedgeHandle, OpenMesh::HalfedgeHandle) override {}
    void set_face(OpenMesh::HalfedgeHandle, OpenMesh::FaceHandle) override {}
    void request_face_texcoords2D() override {}
    void set_texcoord(OpenMesh::HalfedgeHandle, const OpenMesh::Vec2f&) override {}
    void set_texcoord(OpenMesh::VertexHandle, const OpenMesh::Vec3f&) override {}
    void set_texcoord(OpenMesh::HalfedgeHandle, const OpenMesh::Vec3f&) override {}
    void set_status(OpenMesh::HalfedgeHandle, const OpenMesh::Attributes::StatusInfo&) override {}
    void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec3uc&) override {}
    void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec4uc&) override {}
    void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec3f&) override {}
    void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec4f&) override {}
    void set_status(OpenMesh::EdgeHandle, const OpenMesh::Attributes::StatusInfo&) override {}
    void set_normal(OpenMesh::FaceHandle, const OpenMesh::Vec3f&) override {}
    void set_normal(OpenMesh::FaceHandle, const OpenMesh::Vec3d&) override {}
    void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec3uc&) override {}
    void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec4uc&) override {}
    void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec3f&) override {}
    void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec4f&) override {}
    void set_status(OpenMesh::FaceHandle, const OpenMesh::Attributes::StatusInfo&) override {}
    void add_texture_information(int, std::string) override {}

    void reserve(unsigned int vertices, unsigned int, unsigned int faces) override {
        out_.vertices.reserve(vertices);
        out_.triangles.reserve(faces);
    }
    std::size_t n_vertices() const override { return out_.vertices.size(); }
    std::size_t n_faces() const override { return faces_; }
    std::size_t n_edges() const override { return 0; }

private:
    bool valid(OpenMesh::VertexHandle v) const noexcept {
        return v.idx() >= 0 && static_cast<std::size_t>(v.idx()) < out_.vertices.size();
    }

    indexed_mesh<double>& out_;
    std::vector<std::uint32_t> indices_;
    std::size_t faces_ = 0;
    std::size_t invalid_faces_ = 0;
};

/// Mutes OpenMesh's three log streams for its lifetime, then restores their state.
class mute_openmesh {
public:
    mute_openmesh() noexcept
        : log_(omlog().is_enabled()), out_(omout().is_enabled()), err_(omerr().is_enabled()) {
        omlog().disable();
        omout().disable();
        omerr().disable();
    }
    ~mute_openmesh() {
        if (log_) omlog().enable();
        if (out_) omout().enable();
        if (err_) omerr().enable();
    }
    mute_openmesh(const mute_openmesh&) = delete;
    mute_openmesh& operator=(const mute_openmesh&) = delete;

private:
    bool log_, out_, err_;
};

} // namespace detail

/// Reads a mesh file with OpenMesh's readers (chosen by its extension, any case) into vertices and
/// triangles. Throws `mesh_read_error` when the file is missing, of another format, unreadable,
/// or names vertices it lacks. OpenMesh's log and error streams are muted while it reads (and
/// restored after). Only for files known to be good: see the file comment.
[[nodiscard]] inline indexed_mesh<double>
read_mesh_file_with_openmesh(const std::filesystem::path& path) {
    const std::string name = path.string();
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
        throw mesh_read_error("cannot open mesh file '" + name + "': no such file");
    if (!std::filesystem::is_regular_file(path, ec))
        throw mesh_read_error("cannot open mesh file '" + name + "': not a regular file");
    std::string ext = path.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".off" && ext != ".obj" && ext != ".ply" && ext != ".stl")
        throw mesh_read_error("cannot read mesh file '" + name + "': unknown format '" + ext +
                              "' (photon reads .off, .obj, .ply and .stl)");
    const detail::mute_openmesh mute;
    indexed_mesh<double> out;
    detail::indexed_importer importer(out);
    OpenMesh::IO::Options options;
    if (!OpenMesh::IO::IOManager().read(name, importer, options))
        throw mesh_read_error("cannot read mesh file '" + name + "': not a valid " +
                              ext.substr(1) + " file");
    if (importer.invalid_faces() > 0)
        throw mesh_read_error("cannot read mesh file '" + name + "': " +
                              std::to_string(importer.invalid_faces()) +
                              " faces name vertices the file does not have");
    return out;
}

} // namespace photon
