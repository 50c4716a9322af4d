#pragma once
/// \file
/// A bounding volume hierarchy over primitives given by their boxes, built once with the binned
/// surface area heuristic (Wald, "On fast Construction of SAH-based Bounding Volume Hierarchies",
/// 2007): at each node, the centroids are binned along each axis into `bins` slabs, and the split
/// between two slabs that minimises `traversal_cost + (A_left N_left + A_right N_right) / A`
/// is taken when it is cheaper than a leaf (cost N). Nodes are stored depth first: the left
/// child of an inner node follows it, the right child is at `right_or_first`.
#include <photon/mesh/aabb.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <numeric>
#include <span>
#include <vector>

namespace photon {

/// How the BVH is built.
struct bvh_options {
    int bins = 16;                  ///< slabs per axis in the binned SAH
    double traversal_cost = 2.0;    ///< cost of one inner node, in units of one primitive test (2: leaves of ~3; 1 to 5 measured alike)
    std::uint32_t max_leaf_size = 8; ///< larger nodes are always split when they can be
    int max_depth = 60;             ///< the traversal stack holds 64 entries
};

/// The BVH: nodes and the primitive order (leaves reference `order()` ranges).
template <std::floating_point T>
class bvh {
public:
    /// One node: a leaf when `count > 0` (primitives `order[right_or_first .. + count)`).
    struct node {
        aabb<T> box;
        std::uint32_t right_or_first = 0;
        std::uint32_t count = 0;
    };

    bvh() = default;

    /// Builds over primitives with the given boxes (all non-empty).
    explicit bvh(std::span<const aabb<T>> boxes, const bvh_options& options = {}) {
        build(boxes, options);
    }

    /// The nodes, root first (empty when there are no primitives).
    [[nodiscard]] const std::vector<node>& nodes() const noexcept { return nodes_; }
    /// Primitive indices in leaf order.
    [[nodiscard]] const std::vector<std::uint32_t>& order() const noexcept { return order_; }
    /// Deepest leaf (root = 0).
    [[nodiscard]] int depth() const noexcept { return depth_; }

    /// Visits the leaves a ray may reach within (t_min, t_max), nearest box first.
    /// `leaf(first, count, t_max)` tests primitives `order[first .. first + count)` and returns
    /// the new t_max (smaller after a hit), which prunes the rest of the traversal.
    template <class Leaf>
    T traverse(const basic_ray<T>& ray, T t_min, T t_max, Leaf&& leaf) const noexcept {
        if (nodes_.empty()) return t_max;
        const box_ray<T> r(ray);
        if (enter_box(r, nodes_[0].box, t_min, t_max) == std::numeric_limits<T>::infinity())
            return t_max;
        std::array<std::uint32_t, 64> stack;
        int top = 0;
        std::uint32_t current = 0;
        for (;;) {
            const node& n = nodes_[current];
            if (n.count > 0) {
                t_max = leaf(n.right_or_first, n.count, t_max);
            } else {
                const std::uint32_t left = current + 1, right = n.right_or_first;
                const T t_left = enter_box(r, nodes_[left].box, t_min, t_max);
                const T t_right = enter_box(r, nodes_[right].box, t_min, t_max);
                constexpr T miss = std::numeric_limits<T>::infinity();
                if (t_left != miss && t_right != miss) {
                    const bool left_first = t_left <= t_right;
                    stack[static_cast<std::size_t>(top++)] = left_first ? right : left;
                    current = left_first ? left : right;
                    continue;
                }
                if (t_left != miss) { current = left; continue; }
                if (t_right != miss) { current = right; continue; }
            }
            // Pop, skipping nodes that a closer hit found since has put out of reach.
            for (;;) {
                if (top == 0) return t_max;
                current = stack[static_cast<std::size_t>(--top)];
                if (enter_box(r, nodes_[current].box, t_min, t_max) !=
                    std::numeric_limits<T>::infinity())
                    break;
            }
        }
    }

private:
    struct item {
        aabb<T> box;
        vec3<T> centroid;
    };

    void build(std::span<const aabb<T>> boxes, const bvh_options& options) {
        const auto n = static_cast<std::uint32_t>(boxes.size());
        order_.resize(n);
        std::iota(order_.begin(), order_.end(), 0u);
        if (n == 0) return;
        items_.resize(n);
        for (std::uint32_t i = 0; i < n; ++i)
            items_[i] = {boxes[i], (boxes[i].lo + boxes[i].hi) * T(0.5)};
        nodes_.reserve(2 * static_cast<std::size_t>(n));
        build_node(0, n, 0, options);
        items_.clear();
        items_.shrink_to_fit();
    }

    // Builds the node for order_[first, last) and returns its index.
    std::uint32_t build_node(std::uint32_t first, std::uint32_t last, int depth,
                             const bvh_options& options) {
        const auto index = static_cast<std::uint32_t>(nodes_.size());
        nodes_.push_back({});
        depth_ = std::max(depth_, depth);
        aabb<T> box, centroids;
        for (std::uint32_t i = first; i < last; ++i) {
            box.extend(items_[order_[i]].box);
            centroids.extend(items_[order_[i]].centroid);
        }
        nodes_[index].box = box;
        const std::uint32_t count = last - first;
        const auto make_leaf = [&] {
            nodes_[index].right_or_first = first;
            nodes_[index].count = count;
            return index;
        };
        if (count == 1 || depth >= options.max_depth) return make_leaf();

        // Binned SAH over the three axes.
        const int bins = std::max(2, options.bins);
        struct bin {
            aabb<T> box;
            std::uint32_t count = 0;
        };
        std::vector<bin> binned(static_cast<std::size_t>(bins));
        std::vector<T> right_area(static_cast<std::size_t>(bins));
        std::vector<std::uint32_t> right_count(static_cast<std::size_t>(bins));
        double best_cost = std::numeric_limits<double>::infinity();
        int best_axis = -1, best_split = 0;
        const vec3<T> extent = centroids.extent();
        for (int axis = 0; axis < 3; ++axis) {
            if (!(extent[axis] > T(0))) continue;
            const T scale = T(bins) / extent[axis];
            std::fill(binned.begin(), binned.end(), bin{});
            for (std::uint32_t i = first; i < last; ++i) {
                const item& it = items_[order_[i]];
                bin& b = binned[bin_of(it.centroid[axis], centroids.lo[axis], scale, bins)];
                b.box.extend(it.box);
                ++b.count;
            }
            // Sweep from the right, then from the left: split s puts bins [0, s) on the left.
            aabb<T> acc;
            std::uint32_t acc_count = 0;
            for (int s = bins - 1; s > 0; --s) {
                acc.extend(binned[static_cast<std::size_t>(s)].box);
                acc_count += binned[static_cast<std::size_t>(s)].count;
                right_area[static_cast<std::size_t>(s)] = acc.area();
                right_count[static_cast<std::size_t>(s)] = acc_count;
            }
            acc = {};
            acc_count = 0;
            for (int s = 1; s < bins; ++s) {
                acc.extend(binned[static_cast<std::size_t>(s - 1)].box);
                acc_count += binned[static_cast<std::size_t>(s - 1)].count;
                const std::uint32_t rc = right_count[static_cast<std::size_t>(s)];
                if (acc_count == 0 || rc == 0) continue;
                const double cost = double(acc.area()) * acc_count +
                                    double(right_area[static_cast<std::size_t>(s)]) * rc;
                if (cost < best_cost) {
                    best_cost = cost;
                    best_axis = axis;
                    best_split = s;
                }
            }
        }
        if (best_axis < 0) return make_leaf(); // every centroid in one point: cannot split
        const double area = box.area();
        const double split_cost =
            options.traversal_cost + (area > 0.0 ? best_cost / area : double(count));
        if (count <= options.max_leaf_size && split_cost >= double(count)) return make_leaf();

        const T scale = T(bins) / extent[best_axis];
        const T lo = centroids.lo[best_axis];
        const auto middle = std::partition(
            order_.begin() + first, order_.begin() + last, [&](std::uint32_t p) {
                return int(bin_of(items_[p].centroid[best_axis], lo, scale, bins)) < best_split;
            });
        const auto mid = static_cast<std::uint32_t>(middle - order_.begin());
        build_node(first, mid, depth + 1, options);
        nodes_[index].right_or_first = build_node(mid, last, depth + 1, options);
        nodes_[index].count = 0;
        return index;
    }

    static std::size_t bin_of(T c, T lo, T scale, int bins) noexcept {
        const auto b = static_cast<int>((c - lo) * scale);
        return static_cast<std::size_t>(std::clamp(b, 0, bins - 1));
    }

    std::vector<node> nodes_;
    std::vector<std::uint32_t> order_;
    std::vector<item> items_;
    int depth_ = 0;
};

} // namespace photon
