#pragma once
/// \file
/// `face_builder`: turns a file's polygons into an `indexed_mesh`'s triangles, as photon's OpenMesh
/// importer did (so that good files read to the same triangles): repeated vertices that follow
/// each other (cyclically) are dropped, a polygon left with fewer than three vertices is counted
/// in `dropped_faces`, and the rest is split into the fan (v0, vi, vi+1), right for the convex
/// polygons mesh files hold. Indices are checked by the format readers before they come here.
#include <photon/mesh/indexed_mesh.hpp>

#include <algorithm>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace photon::detail {

/// Adds polygons to a mesh as triangle fans.
class face_builder {
public:
    explicit face_builder(indexed_mesh<double>& out) noexcept : out_(out) {}

    /// Adds one polygon (indices already in range).
    void add(std::span<const std::uint32_t> face) {
        indices_.clear();
        for (const auto i : face)
            if (indices_.empty() || indices_.back() != i) indices_.push_back(i);
        while (indices_.size() > 1 && indices_.back() == indices_.front()) indices_.pop_back();
        if (indices_.size() < 3) {
            ++out_.dropped_faces;
            return;
        }
        for (std::size_t k = 1; k + 1 < indices_.size(); ++k)
            out_.triangles.push_back({indices_[0], indices_[k], indices_[k + 1]});
    }

    /// Adds a polygon after removing every repeat of a vertex (the first stays), as OpenMesh's
    /// OBJ reader does before it hands a face over; fewer than three left: dropped.
    void add_unique(std::span<const std::uint32_t> face) {
        // By sorting (value, position) pairs: O(n log n), so a polygon of a million corners
        // costs no more than reading it.
        order_.clear();
        for (std::size_t k = 0; k < face.size(); ++k)
            order_.push_back({face[k], static_cast<std::uint32_t>(k)});
        std::sort(order_.begin(), order_.end());
        keep_.assign(face.size(), false);
        for (std::size_t k = 0; k < order_.size(); ++k)
            if (k == 0 || order_[k].first != order_[k - 1].first) keep_[order_[k].second] = true;
        unique_.clear();
        for (std::size_t k = 0; k < face.size(); ++k)
            if (keep_[k]) unique_.push_back(face[k]);
        add(unique_);
    }

    /// Counts a face dropped before it came here (an STL triangle whose merged corners repeat).
    void drop() noexcept { ++out_.dropped_faces; }

private:
    indexed_mesh<double>& out_;
    std::vector<std::uint32_t> indices_;
    std::vector<std::uint32_t> unique_;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> order_;
    std::vector<bool> keep_;
};

} // namespace photon::detail
