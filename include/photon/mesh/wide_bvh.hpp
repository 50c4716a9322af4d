#pragma once
/// \file
/// A wide BVH (8 children a node by default) for traversal, collapsed from the binary SAH tree of
/// bvh.hpp: each node holds the float boxes of its children side by side (structure of arrays),
/// so one ray meets them with a few 4-lane (or one 8-lane) operations; the children hit are
/// visited nearest first. Leaves are the binary tree's leaves (ranges of `bvh::order()`), so
/// primitives stay in the same order.
///
/// Conservative in float around double geometry: every box is rounded outward to float (lo down,
/// hi up); the ray's origin is rounded both ways, and each slab plane is measured from the
/// rounded origin that can only widen the slab (lo planes from the origin rounded up, hi planes
/// from it rounded down); the entry distance is computed with 1 / direction shrunk, the exit with
/// it grown, by 8 float roundings, which covers the roundings of the subtraction, the product and
/// the reciprocal (Ize, "Robust BVH Ray Traversal", JCGT 2(2), 2013, gives 2 gamma(3) for one
/// precision); t_max is rounded up to float (the origin and t bounds by up to 2 ulps, see
/// `float_above`). So a box the double ray touches within
/// [t_min, t_max] (t_min >= 0) is never culled, and the BVH finds exactly the hit the brute-force
/// loop finds with the same primitive test. A 0 * inf = NaN (the origin on a slab plane of a ray
/// parallel to it) leaves the interval as it was: also conservative.
///
/// The 4-lane operations use GCC's vector extensions (GCC and Clang; SSE2 on x86-64 without any
/// -march flag), with a plain loop elsewhere. On x86-64 CPUs with AVX2 (asked at run time) a
/// node's 8 lanes are tested in one register by a traversal compiled for AVX2 alone: the same
/// operations lane by lane, so the same leaves in the same order. The roundings of the ray's
/// origin and t bounds, and the ordering of the children hit, take no branch: for random rays
/// those branches were mispredicted about half the time, most of a ray's cost.
#include <photon/mesh/bvh.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace photon {

namespace detail {

#if defined(__GNUC__)
/// Four floats in one SSE register (GCC's vector extensions; Clang has them too).
typedef float float4 __attribute__((vector_size(16)));
typedef std::int32_t int4 __attribute__((vector_size(16)));
[[nodiscard]] inline float4 load4(const float* p) noexcept {
    float4 v;
    __builtin_memcpy(&v, p, sizeof v);
    return v;
}
[[nodiscard]] inline float4 splat4(float x) noexcept { return float4{x, x, x, x}; }
/// a > b ? a : b lane by lane: b where a is NaN (x86's maxps).
[[nodiscard]] inline float4 max4(float4 a, float4 b) noexcept { return a > b ? a : b; }
/// a < b ? a : b lane by lane: b where a is NaN (x86's minps).
[[nodiscard]] inline float4 min4(float4 a, float4 b) noexcept { return a < b ? a : b; }
/// Bit i set where a[i] <= b[i].
[[nodiscard]] inline unsigned le_bits(float4 a, float4 b) noexcept {
    const int4 m = a <= b;
#if defined(__SSE__)
    return unsigned(__builtin_ia32_movmskps(reinterpret_cast<float4>(m)));
#else
    return unsigned(m[0] & 1) | unsigned(m[1] & 2) | unsigned(m[2] & 4) | unsigned(m[3] & 8);
#endif
}
inline void store4(float* p, float4 v) noexcept { __builtin_memcpy(p, &v, sizeof v); }
#else
/// Four floats, lane by lane (where GCC's vector extensions are missing).
struct float4 {
    float v[4];
    friend float4 operator-(float4 a, float4 b) noexcept {
        for (int i = 0; i < 4; ++i) a.v[i] -= b.v[i];
        return a;
    }
    friend float4 operator*(float4 a, float4 b) noexcept {
        for (int i = 0; i < 4; ++i) a.v[i] *= b.v[i];
        return a;
    }
};
[[nodiscard]] inline float4 load4(const float* p) noexcept { return {{p[0], p[1], p[2], p[3]}}; }
[[nodiscard]] inline float4 splat4(float x) noexcept { return {{x, x, x, x}}; }
[[nodiscard]] inline float4 max4(float4 a, float4 b) noexcept {
    for (int i = 0; i < 4; ++i) a.v[i] = a.v[i] > b.v[i] ? a.v[i] : b.v[i];
    return a;
}
[[nodiscard]] inline float4 min4(float4 a, float4 b) noexcept {
    for (int i = 0; i < 4; ++i) a.v[i] = a.v[i] < b.v[i] ? a.v[i] : b.v[i];
    return a;
}
[[nodiscard]] inline unsigned le_bits(float4 a, float4 b) noexcept {
    unsigned bits = 0;
    for (int i = 0; i < 4; ++i) bits |= unsigned(a.v[i] <= b.v[i]) << i;
    return bits;
}
inline void store4(float* p, float4 v) noexcept {
    for (int i = 0; i < 4; ++i) p[i] = v.v[i];
}
#endif

#if defined(__GNUC__) && defined(__x86_64__)
/// True when the CPU runs AVX2 code (and the OS saves its registers), asked once.
[[nodiscard]] inline bool has_avx2() noexcept {
    static const bool yes = __builtin_cpu_supports("avx2");
    return yes;
}

/// The slab test of an 8-lane node in one AVX register: the two 4-lane halves of wide_bvh's
/// SSE2 test side by side, the same operations lane by lane (maxps/minps keep the second operand
/// where the first is NaN). Writes each lane's entry distance, returns the bits of the lanes hit.
/// Only called from functions compiled for AVX2.
[[gnu::target("avx2")]] inline unsigned slab_test8(const float (*bounds)[8], const int* near_row,
                                                   const int* far_row, const float4* near_origin,
                                                   const float4* far_origin,
                                                   const float4* near_inverse,
                                                   const float4* far_inverse, float4 t_min,
                                                   float4 t_max, float* t_near) noexcept {
    typedef float float8 __attribute__((vector_size(32)));
    const float t0_ = t_min[0], t1_ = t_max[0];
    float8 lo = {t0_, t0_, t0_, t0_, t0_, t0_, t0_, t0_};
    float8 hi = {t1_, t1_, t1_, t1_, t1_, t1_, t1_, t1_};
    for (int a = 0; a < 3; ++a) {
        float8 near, far;
        __builtin_memcpy(&near, bounds[near_row[a]], sizeof near);
        __builtin_memcpy(&far, bounds[far_row[a]], sizeof far);
        const float8 t0 = (near - near_origin[a][0]) * near_inverse[a][0];
        const float8 t1 = (far - far_origin[a][0]) * far_inverse[a][0];
        lo = t0 > lo ? t0 : lo;
        hi = t1 < hi ? t1 : hi;
    }
    __builtin_memcpy(t_near, &lo, sizeof lo);
    return unsigned(__builtin_ia32_movmskps256(reinterpret_cast<float8>(lo <= hi)));
}
#endif

/// A float >= v (v not -inf), without a branch: the nearest float stepped up by at least one
/// ulp (|f| 2^-23 >= ulp(f); the sum rounds to no less than f + ulp, a float), and by the
/// smallest normal float, which covers a v that rounds to 0 or to a subnormal (also with
/// flush-to-zero). Up to 2 ulps above v: the traversal's own roundings, which are unpredictable
/// for random rays, cost no branch.
template <std::floating_point T>
[[nodiscard]] inline float float_above(T v) noexcept {
    const float f = static_cast<float>(v);
    return f + (std::fabs(f) * 0x1p-23f + std::numeric_limits<float>::min());
}

/// A float <= v (v not +inf), without a branch: `float_above`'s mirror.
template <std::floating_point T>
[[nodiscard]] inline float float_below(T v) noexcept {
    const float f = static_cast<float>(v);
    return f - (std::fabs(f) * 0x1p-23f + std::numeric_limits<float>::min());
}

/// v rounded to a float toward -inf (down) or +inf (up): the nearest float, stepped one ulp
/// outward when that rounded the wrong way (by its bits, as std::nextafter would, inline and
/// without a branch on the common path: which way the rounding went is unpredictable).
template <std::floating_point T>
[[nodiscard]] inline float round_to_float(T v, bool down) noexcept {
    const float f = static_cast<float>(v);
    const bool wrong = down ? T(f) > v : T(f) < v; // f is then finite: infinities never are
    const auto bits = std::bit_cast<std::uint32_t>(f);
    if ((bits & 0x7fffffffu) == 0) // +-0: the step crosses zero (rare)
        return wrong ? std::bit_cast<float>(down ? 0x80000001u : 0x00000001u) : f;
    // Away from zero when the sign matches the direction (negative and down, positive and up).
    const std::uint32_t away = ((bits >> 31) != 0) == down ? 1u : 0xffffffffu;
    return std::bit_cast<float>(bits + (wrong ? away : 0u));
}

} // namespace detail

/// The Width-wide tree of a `bvh<T>` (Width a multiple of 4), traversed in float.
template <std::floating_point T, int Width = 8>
class wide_bvh {
    static_assert(Width % 4 == 0 && Width <= 32, "photon::wide_bvh: Width must be 4, 8, ...");

public:
    /// Children a node.
    static constexpr int width = Width;

    /// One node: the boxes of its children as lanes (an unused lane holds an empty box, which
    /// no ray enters), and per child its node index (count 0) or its leaf range (count > 0).
    struct alignas(64) node {
        /// lo x, lo y, lo z, hi x, hi y, hi z, each for lanes 0 .. Width - 1.
        float bounds[6][Width];
        std::uint32_t child[Width];
        std::uint32_t count[Width];
    };

    wide_bvh() = default;

    /// Collapses `tree`: each wide node takes the binary node's two children, then keeps opening
    /// the inner child of largest surface area until it has Width (or only leaves are left). An
    /// inner binary node over at most `merge` primitives becomes one leaf instead (its
    /// primitives are one range of `order()`, the tree being stored depth first): fewer, fuller
    /// wide nodes for a few more primitive tests.
    explicit wide_bvh(const bvh<T>& tree, std::uint32_t merge = 4) : merge_(merge) {
        if (tree.nodes().empty()) return;
        nodes_.reserve(tree.nodes().size() / 2 + 1);
        const auto& b = tree.nodes();
        ranges_.resize(b.size());
        range_of(b, 0);
        if (is_leaf(b, 0)) {
            // A single leaf: a root with that one child.
            nodes_.push_back(empty_node());
            set_lane(nodes_[0], 0, b[0].box, ranges_[0].first, ranges_[0].count);
        } else {
            collapse(b, 0);
        }
        ranges_.clear();
        ranges_.shrink_to_fit();
        large_ = nodes_.size() * sizeof(node) > (std::size_t(256) << 10);
    }

    /// The nodes, root first (empty for an empty tree).
    [[nodiscard]] const std::vector<node>& nodes() const noexcept { return nodes_; }

    /// Visits the leaves a ray may reach within (t_min, t_max), t_min >= 0, nearest box first, as
    /// `bvh::traverse` does: `leaf(first, count, t_max)` returns the new t_max.
    template <class Leaf>
    T traverse(const basic_ray<T>& ray, T t_min, T t_max, Leaf&& leaf) const noexcept {
        return traverse(ray, t_min, t_max, leaf, [](std::uint32_t, std::uint32_t) {});
    }

    /// `traverse` on the SSE2 path whatever the CPU (every x86-64 one runs it): what a CPU
    /// without AVX2 computes, for the tests that compare the two paths leaf by leaf.
    template <class Leaf>
    T traverse_portable(const basic_ray<T>& ray, T t_min, T t_max, Leaf&& leaf) const noexcept {
        const auto none = [](std::uint32_t, std::uint32_t) {};
        return walk<false>(ray, t_min, t_max, leaf, none);
    }

    /// True when `traverse` takes the AVX2 path on this CPU (the same leaves, in the same order).
    [[nodiscard]] static bool uses_avx2() noexcept {
#if defined(__GNUC__) && defined(__x86_64__)
        return Width == 8 && detail::has_avx2();
#else
        return false;
#endif
    }

    /// The same, calling `prefetch(first, count)` as soon as a leaf is found to be entered
    /// (before its turn comes): a hint to start loading its primitives (on trees whose nodes
    /// exceed 256 KB only: on smaller ones the primitives are likely cached too).
    /// On x86-64 CPUs with AVX2 (checked once, at run time) the 8 lanes of a node are tested in
    /// one 8-lane register; elsewhere in two 4-lane halves (SSE2). The same operations on each
    /// lane either way: the same boxes entered, the same order.
    template <class Leaf, class Prefetch>
    T traverse(const basic_ray<T>& ray, T t_min, T t_max, Leaf&& leaf,
               Prefetch&& prefetch) const noexcept {
#if defined(__GNUC__) && defined(__x86_64__)
        if constexpr (Width == 8)
            if (detail::has_avx2()) return traverse_avx2(ray, t_min, t_max, leaf, prefetch);
#endif
        return walk<false>(ray, t_min, t_max, leaf, prefetch);
    }

private:
#if defined(__GNUC__) && defined(__x86_64__)
    // The traversal compiled for AVX2, everything it calls inlined into it (`flatten`: the
    // leaf's primitive test too), so that the 8-lane test is one instruction per operation.
    template <class Leaf, class Prefetch>
    [[gnu::target("avx2"), gnu::flatten]] T traverse_avx2(const basic_ray<T>& ray, T t_min,
                                                          T t_max, Leaf& leaf,
                                                          Prefetch& prefetch) const noexcept {
        return walk<true>(ray, t_min, t_max, leaf, prefetch);
    }
#endif

    // The traversal; Avx: the node test in one 8-lane register (only inside traverse_avx2).
    template <bool Avx, class Leaf, class Prefetch>
    [[gnu::always_inline]] inline T walk(const basic_ray<T>& ray, T t_min, T t_max, Leaf& leaf,
                                         Prefetch& prefetch) const noexcept {
        const auto make_entry = [&](const node& n, int lane, const float* t_near) {
            return enter(n, lane, t_near, prefetch);
        };
        if (nodes_.empty()) return t_max;
        // 8 float roundings: entry distances shrink, exit distances grow (see the file comment).
        constexpr float shrink = 1.0f - 8.0f * std::numeric_limits<float>::epsilon();
        constexpr float grow = 1.0f + 8.0f * std::numeric_limits<float>::epsilon();
        // Per axis: which row of a node's bounds is the near plane, the rounded origin each
        // plane is measured from, and the shrunk or grown reciprocal, broadcast to 4 lanes.
        int near_row[3], far_row[3];
        detail::float4 near_origin[3], far_origin[3], near_inverse[3], far_inverse[3];
        const T origin[3] = {ray.origin().x, ray.origin().y, ray.origin().z};
        const T direction[3] = {ray.direction().x, ray.direction().y, ray.direction().z};
        for (int a = 0; a < 3; ++a) {
            const T d = direction[a];
            const float lo_origin = detail::float_above(origin[a]); // for lo planes
            const float hi_origin = detail::float_below(origin[a]); // for hi planes
            const float inverse = static_cast<float>(T(1) / d); // +-inf for a zero component
            // Without branches: the signs of a random ray's components are unpredictable.
            const int negative = std::signbit(d) ? 1 : 0;
            near_row[a] = a + 3 * negative;
            far_row[a] = a + 3 - 3 * negative;
            const float o[2] = {lo_origin, hi_origin};
            near_origin[a] = detail::splat4(o[negative]);
            far_origin[a] = detail::splat4(o[1 - negative]);
            near_inverse[a] = detail::splat4(inverse * shrink);
            far_inverse[a] = detail::splat4(inverse * grow);
        }
        const detail::float4 t_min_4 = detail::splat4(detail::float_below(t_min));
        float t_max_f = detail::float_above(t_max);

        // The entry being visited is kept out of the stack: of the children a node's test hits,
        // the nearest is visited next and the others are pushed, farthest deepest. Each entry
        // keeps its box's entry distance, so that one a closer hit has put out of reach since
        // it was pushed is dropped without a second box test.
        entry stack[(Width - 1) * 64 + Width];
        int top = 0;
        entry current{0, 0, 0.0f};
        for (;;) {
            if (current.count > 0) {
                t_max = leaf(current.index, current.count, t_max);
                t_max_f = detail::float_above(t_max);
            } else {
                const node& n = nodes_[current.index];
                // The slab test of the boxes, 4 lanes at a time; a NaN distance (0 * inf)
                // leaves the interval as it was.
                float t_near[Width] = {};
                unsigned hits = 0;
                const detail::float4 t_max_4 = detail::splat4(t_max_f);
#if defined(__GNUC__) && defined(__x86_64__)
                if constexpr (Avx && Width == 8)
                    hits = detail::slab_test8(n.bounds, near_row, far_row, near_origin,
                                              far_origin, near_inverse, far_inverse, t_min_4,
                                              t_max_4, t_near);
                else
#endif
                for (int c = 0; c < Width; c += 4) {
                    // Lanes are filled from 0: an unused first lane (lo > hi) ends the node.
                    if (c > 0 && !(n.bounds[0][c] <= n.bounds[3][c])) break;
                    detail::float4 lo = t_min_4, hi = t_max_4;
                    for (int a = 0; a < 3; ++a) {
                        const detail::float4 t0 =
                            (detail::load4(&n.bounds[near_row[a]][c]) - near_origin[a]) *
                            near_inverse[a];
                        const detail::float4 t1 =
                            (detail::load4(&n.bounds[far_row[a]][c]) - far_origin[a]) *
                            far_inverse[a];
                        lo = detail::max4(t0, lo);
                        hi = detail::min4(t1, hi);
                    }
                    hits |= detail::le_bits(lo, hi) << c;
                    detail::store4(&t_near[c], lo);
                }
                if (hits != 0) {
                    // Nearest first. One or two lanes, the common cases, take one path without
                    // a branch on which (a random ray's count is unpredictable): a lone lane is
                    // written to the stack too, as its own farther one, but the stack does not
                    // grow by it.
                    const int first = std::countr_zero(hits);
                    hits &= hits - 1;
                    if ((hits & (hits - 1)) == 0) {
                        // Selections by masks: GCC turns the conditional forms into branches.
                        const int two = -int(hits != 0);
                        const int other = first ^ ((first ^ std::countr_zero(hits)) & two);
                        const int swap = -int(t_near[other] < t_near[first]);
                        const int flip = (first ^ other) & swap;
                        stack[top] = make_entry(n, other ^ flip, t_near);
                        top -= two;
                        current = make_entry(n, first ^ flip, t_near);
                        continue;
                    }
                    // Three or more: each lane's rank among those hit (nearer ones, and
                    // equally near ones of lower lanes: the order a stable sort gives), by
                    // 4-lane comparisons, then each written where its rank puts it (farthest
                    // deepest; the nearest, rank 0, one slot above the new top, whence it is
                    // taken): no branch but the loop's.
                    const unsigned all = hits | (1u << first);
                    const int k = std::popcount(all);
                    for (unsigned rest = all; rest != 0; rest &= rest - 1) {
                        const int l = std::countr_zero(rest);
                        const detail::float4 t_l = detail::splat4(t_near[l]);
                        unsigned before = 0, after = 0; // lanes with t <= t_l, t_l <= t
                        for (int c = 0; c < Width; c += 4) {
                            const detail::float4 t_c = detail::load4(&t_near[c]);
                            before |= detail::le_bits(t_c, t_l) << c;
                            after |= detail::le_bits(t_l, t_c) << c;
                        }
                        const unsigned lower = (1u << l) - 1;
                        const int rank =
                            std::popcount(all & ((before & ~after) | (before & after & lower)));
                        stack[top + k - 1 - rank] = make_entry(n, l, t_near);
                    }
                    top += k - 1;
                    current = stack[top];
                    continue;
                }
            }
            // Pop, dropping what a closer hit found since has put out of reach.
            for (;;) {
                if (top == 0) return t_max;
                current = stack[--top];
                if (current.t <= t_max_f) break;
            }
        }
    }

    struct entry {
        std::uint32_t index, count;
        float t;
    };

    // The stack entry of lane `lane` of n, with its loads started, only for trees larger than a
    // core's L2 cache, where the loads miss: a leaf's primitives through `prefetch`, an inner
    // child's node by a cache hint. On a smaller tree no branch on which kind the lane is (a
    // random ray's is unpredictable). Always inlined: called once or more per node visited.
    template <class Prefetch>
    [[gnu::always_inline]] inline entry enter(const node& n, int lane, const float* t_near,
                                              Prefetch& prefetch) const noexcept {
        const auto l = static_cast<std::size_t>(lane);
        if (large_) {
            if (n.count[l] > 0) {
                prefetch(n.child[l], n.count[l]);
            } else {
#if defined(__GNUC__)
                const char* p = reinterpret_cast<const char*>(&nodes_[n.child[l]]);
                for (std::size_t b = 0; b < sizeof(node); b += 64) __builtin_prefetch(p + b);
#endif
            }
        }
        return entry{n.child[l], n.count[l], t_near[l]};
    }

    static node empty_node() noexcept {
        node n{};
        for (int lane = 0; lane < Width; ++lane) {
            for (int a = 0; a < 3; ++a) {
                n.bounds[a][lane] = std::numeric_limits<float>::infinity();
                n.bounds[a + 3][lane] = -std::numeric_limits<float>::infinity();
            }
            n.child[lane] = 0;
            n.count[lane] = 0;
        }
        return n;
    }

    static void set_lane(node& n, int lane, const aabb<T>& box, std::uint32_t child,
                         std::uint32_t count) noexcept {
        const auto l = static_cast<std::size_t>(lane);
        for (int a = 0; a < 3; ++a) {
            n.bounds[a][l] = detail::round_to_float(box.lo[a], true);
            n.bounds[a + 3][l] = detail::round_to_float(box.hi[a], false);
        }
        n.child[l] = child;
        n.count[l] = count;
    }

    struct range {
        std::uint32_t first = 0, count = 0;
    };

    // The primitives under binary node b (one range: leaves are numbered depth first).
    range range_of(const std::vector<typename bvh<T>::node>& bin, std::uint32_t b) {
        if (bin[b].count > 0) return ranges_[b] = {bin[b].right_or_first, bin[b].count};
        const range l = range_of(bin, b + 1), r = range_of(bin, bin[b].right_or_first);
        return ranges_[b] = {std::min(l.first, r.first), l.count + r.count};
    }

    // A lane of its own: a binary leaf, or a subtree small enough to merge into one.
    [[nodiscard]] bool is_leaf(const std::vector<typename bvh<T>::node>& bin,
                               std::uint32_t b) const noexcept {
        return bin[b].count > 0 || ranges_[b].count <= merge_;
    }

    // Makes the wide node for binary inner node b and returns its index.
    std::uint32_t collapse(const std::vector<typename bvh<T>::node>& bin, std::uint32_t b) {
        std::array<std::uint32_t, Width> kids{b + 1, bin[b].right_or_first};
        int size = 2;
        while (size < Width) {
            int best = -1;
            T best_area = -1;
            for (int i = 0; i < size; ++i) {
                const std::uint32_t k = kids[static_cast<std::size_t>(i)];
                if (!is_leaf(bin, k) && bin[k].box.area() > best_area) {
                    best_area = bin[k].box.area();
                    best = i;
                }
            }
            if (best < 0) break;
            const std::uint32_t open = kids[static_cast<std::size_t>(best)];
            kids[static_cast<std::size_t>(best)] = open + 1;
            kids[static_cast<std::size_t>(size++)] = bin[open].right_or_first;
        }
        const auto index = static_cast<std::uint32_t>(nodes_.size());
        nodes_.push_back(empty_node());
        for (int i = 0; i < size; ++i) {
            const std::uint32_t k = kids[static_cast<std::size_t>(i)];
            if (is_leaf(bin, k)) {
                set_lane(nodes_[index], i, bin[k].box, ranges_[k].first, ranges_[k].count);
            } else {
                const std::uint32_t child = collapse(bin, k);
                set_lane(nodes_[index], i, bin[k].box, child, 0);
            }
        }
        return index;
    }

    std::uint32_t merge_ = 4;
    bool large_ = false; // the nodes exceed 256 KB: prefetch them
    std::vector<range> ranges_; // only while collapsing
    std::vector<node> nodes_;
};

} // namespace photon
