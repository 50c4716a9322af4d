#pragma once
/// \file
/// Photon storage policies: where the tracer puts the photons that stick.
/// - `pointer_storage` (spec): the assignment's `std::vector<photon_t*>`, each pointer into a
///   block of photons the storage owns, so nothing is owned by hand: no leak, no double free, and
///   the pointers stay valid as photons are added (a block never moves or grows past its size);
/// - `contiguous_storage` (physical): a plain `std::vector<photon_t>`.
/// Both are read with `size()`, `operator[]` and range-for, yielding `const photon_t&`, and both
/// take a pass's photons at once with `append(from, threads, finish)`, which the tracer uses.
#include <photon/core/parallel.hpp>
#include <photon/core/photon.hpp>
#include <photon/store/photon_storage.hpp>

#include <algorithm>
#include <concepts>
#include <cstddef>
#include <iterator>
#include <memory>
#include <type_traits>
#include <vector>

namespace photon {

/// The physical bundle's storage: photons side by side in one vector.
class contiguous_storage {
public:
    using const_iterator = std::vector<photon_t>::const_iterator;

    void push_back(const photon_t& p) { photons_.push_back(p); }
    void reserve(std::size_t n) { photons_.reserve(n); }
    void clear() noexcept { photons_.clear(); }
    /// Appends finish(p) for each p of `from`, in order (`threads` unused: one vector's growth).
    /// If `finish` throws, the storage is left as it was.
    template <class Finish>
    void append(const std::vector<photon_t>& from, unsigned /*threads*/, const Finish& finish) {
        const std::size_t first = photons_.size();
        if (photons_.capacity() < first + from.size())
            photons_.reserve(std::max(first + from.size(), 2 * photons_.capacity())); // amortised growth
        try {
            for (const photon_t& p : from) photons_.push_back(finish(p));
        } catch (...) {
            photons_.resize(first);
            throw;
        }
    }
    [[nodiscard]] std::size_t size() const noexcept { return photons_.size(); }
    [[nodiscard]] const photon_t& operator[](std::size_t i) const noexcept { return photons_[i]; }
    [[nodiscard]] const_iterator begin() const noexcept { return photons_.begin(); }
    [[nodiscard]] const_iterator end() const noexcept { return photons_.end(); }
    /// The photons as one contiguous array.
    [[nodiscard]] const std::vector<photon_t>& photons() const noexcept { return photons_; }

private:
    std::vector<photon_t> photons_;
};

/// The spec's storage: a `std::vector<photon_t*>` whose pointees it owns.
class pointer_storage {
public:
    /// Iterates the photons through the pointers.
    class const_iterator {
    public:
        using iterator_category = std::forward_iterator_tag;
        using value_type = photon_t;
        using difference_type = std::ptrdiff_t;
        using pointer = const photon_t*;
        using reference = const photon_t&;

        const_iterator() = default;
        explicit const_iterator(std::vector<photon_t*>::const_iterator it) : it_(it) {}
        reference operator*() const { return **it_; }
        pointer operator->() const { return *it_; }
        const_iterator& operator++() { ++it_; return *this; }
        const_iterator operator++(int) { auto old = *this; ++it_; return old; }
        friend bool operator==(const const_iterator&, const const_iterator&) = default;

    private:
        std::vector<photon_t*>::const_iterator it_;
    };

    pointer_storage() = default;
    pointer_storage(const pointer_storage& other) { copy_from(other); }
    // Moving the vectors keeps every block where it is, so the pointers stay valid.
    pointer_storage(pointer_storage&&) noexcept = default;
    pointer_storage& operator=(const pointer_storage& other) {
        if (this != &other) {
            pointer_storage copy(other);
            *this = std::move(copy);
        }
        return *this;
    }
    pointer_storage& operator=(pointer_storage&&) noexcept = default;
    ~pointer_storage() = default;

    void push_back(const photon_t& p) {
        if (blocks_.empty() || blocks_.back().size == blocks_.back().capacity)
            add_block(std::max<std::size_t>(single_block, pointers_.size() / 2));
        pointers_.push_back(nullptr); // may throw: before the photon is made
        block& b = blocks_.back();
        pointers_.back() = std::construct_at(b.data.get() + b.size, p);
        ++b.size;
    }
    /// Appends finish(p) for each p of `from`, in order, into one new block; the copying and the
    /// pointers are shared among `threads` threads (parallel_for), each writing its own photons.
    /// `finish` is called from several threads at once. If it throws, the storage is left as it was.
    template <class Finish>
    void append(const std::vector<photon_t>& from, unsigned threads, const Finish& finish) {
        if (from.empty()) return;
        const std::size_t n = from.size(), first = pointers_.size();
        block& b = add_block(n);     // if the next line throws, this block stays empty
        pointers_.resize(first + n);
        b.size = n;
        photon_t* const to = b.data.get();
        try {
            parallel_for(n, threads, std::size_t(1) << 13, [&](std::size_t begin, std::size_t end) {
                for (std::size_t i = begin; i < end; ++i) pointers_[first + i] = std::construct_at(to + i, finish(from[i]));
            });
        } catch (...) { // a throwing finish: the storage as it was
            pointers_.resize(first);
            blocks_.pop_back();
            throw;
        }
    }
    void reserve(std::size_t n) { pointers_.reserve(n); }
    void clear() noexcept {
        pointers_.clear();
        blocks_.clear();
    }
    [[nodiscard]] std::size_t size() const noexcept { return pointers_.size(); }
    [[nodiscard]] const photon_t& operator[](std::size_t i) const noexcept { return *pointers_[i]; }
    [[nodiscard]] const_iterator begin() const noexcept { return const_iterator(pointers_.begin()); }
    [[nodiscard]] const_iterator end() const noexcept { return const_iterator(pointers_.end()); }

    /// The assignment's vector of pointers. The pointees belong to this storage and live as long
    /// as it does; do not delete them.
    [[nodiscard]] const std::vector<photon_t*>& pointers() const noexcept { return pointers_; }

private:
    // Photons are made in place in raw memory and never destroyed one by one, so they must be
    // trivially copyable and destructible (a photon is a few vectors).
    static_assert(std::is_trivially_copyable_v<photon_t> && std::is_trivially_destructible_v<photon_t>);
    static constexpr std::size_t single_block = 1024; // photons in push_back's first block

    struct release {
        std::size_t capacity;
        void operator()(photon_t* p) const noexcept { std::allocator<photon_t>().deallocate(p, capacity); }
    };
    // `capacity` photons of raw memory, the first `size` of them made.
    struct block {
        std::unique_ptr<photon_t, release> data;
        std::size_t size = 0, capacity = 0;
    };

    block& add_block(std::size_t capacity) {
        // Room for the block before its memory, so nothing leaks if this throws (doubling: one
        // block a light a pass must not cost a copy of the list each).
        if (blocks_.size() == blocks_.capacity()) blocks_.reserve(std::max<std::size_t>(8, 2 * blocks_.capacity()));
        block b{std::unique_ptr<photon_t, release>(std::allocator<photon_t>().allocate(capacity), release{capacity}), 0,
                capacity};
        return blocks_.emplace_back(std::move(b));
    }

    void copy_from(const pointer_storage& other) {
        if (other.pointers_.empty()) return;
        pointers_.resize(other.pointers_.size());
        block& b = add_block(other.pointers_.size());
        for (std::size_t i = 0; i < other.pointers_.size(); ++i) pointers_[i] = std::construct_at(b.data.get() + i, *other.pointers_[i]);
        b.size = other.pointers_.size();
    }

    std::vector<block> blocks_;
    std::vector<photon_t*> pointers_;
};

static_assert(photon_storage<contiguous_storage>);
static_assert(photon_storage<pointer_storage>);

} // namespace photon
