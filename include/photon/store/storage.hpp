#pragma once
/// \file
/// Photon storage policies: where the tracer puts the photons that stick.
/// - `pointer_storage` (spec): the assignment's `std::vector<photon_t*>`, each pointer into a
///   `std::deque` the storage owns, so nothing is owned by hand: no leak, no double free, and the
///   pointers stay valid as photons are added;
/// - `contiguous_storage` (physical): a plain `std::vector<photon_t>`.
/// Both are read with `size()`, `operator[]` and range-for, yielding `const photon_t&`.
#include <photon/core/photon.hpp>
#include <photon/store/photon_storage.hpp>

#include <concepts>
#include <cstddef>
#include <deque>
#include <iterator>
#include <vector>

namespace photon {

/// The physical bundle's storage: photons side by side in one vector.
class contiguous_storage {
public:
    using const_iterator = std::vector<photon_t>::const_iterator;

    void push_back(const photon_t& p) { photons_.push_back(p); }
    void reserve(std::size_t n) { photons_.reserve(n); }
    void clear() noexcept { photons_.clear(); }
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
    pointer_storage(const pointer_storage& other) : owned_(other.owned_) { relink(); }
    // A deque's move keeps its elements in place, so the pointers stay valid; libstdc++'s deque
    // move constructor allocates, so neither move is noexcept.
    pointer_storage(pointer_storage&&) = default;
    pointer_storage& operator=(const pointer_storage& other) {
        if (this != &other) {
            owned_ = other.owned_;
            relink();
        }
        return *this;
    }
    pointer_storage& operator=(pointer_storage&&) = default;
    ~pointer_storage() = default;

    void push_back(const photon_t& p) {
        owned_.push_back(p);
        pointers_.push_back(&owned_.back());
    }
    void reserve(std::size_t n) { pointers_.reserve(n); }
    void clear() noexcept {
        pointers_.clear();
        owned_.clear();
    }
    [[nodiscard]] std::size_t size() const noexcept { return pointers_.size(); }
    [[nodiscard]] const photon_t& operator[](std::size_t i) const noexcept { return *pointers_[i]; }
    [[nodiscard]] const_iterator begin() const noexcept { return const_iterator(pointers_.begin()); }
    [[nodiscard]] const_iterator end() const noexcept { return const_iterator(pointers_.end()); }

    /// The assignment's vector of pointers. The pointees belong to this storage and live as long
    /// as it does; do not delete them.
    [[nodiscard]] const std::vector<photon_t*>& pointers() const noexcept { return pointers_; }

private:
    void relink() {
        pointers_.clear();
        pointers_.reserve(owned_.size());
        for (auto& p : owned_) pointers_.push_back(&p);
    }

    std::deque<photon_t> owned_;
    std::vector<photon_t*> pointers_;
};

static_assert(photon_storage<contiguous_storage>);
static_assert(photon_storage<pointer_storage>);

} // namespace photon
