#pragma once
/// \file
/// `photon_map`: the deposits of one map (caustic or global; core/deposit.hpp gives their
/// conventions) and the kd-tree over their positions, built once. Read-only after construction:
/// any number of threads may query it at once.
#include <photon/core/deposit.hpp>
#include <photon/map/kd_tree.hpp>

#include <cstddef>
#include <utility>
#include <vector>

namespace photon {

/// Deposits and their kd-tree.
class photon_map {
public:
    /// The empty map.
    photon_map() = default;
    /// Takes the deposits and builds the tree over them.
    explicit photon_map(std::vector<deposit> deposits, kd_tree_options options = {})
        : deposits_(std::move(deposits)), tree_(deposits_, options) {}

    /// The deposits, in the order given (the tree's indices point here).
    [[nodiscard]] const std::vector<deposit>& deposits() const noexcept { return deposits_; }
    /// The kd-tree over the deposits' positions.
    [[nodiscard]] const kd_tree& tree() const noexcept { return tree_; }
    /// Deposits in the map.
    [[nodiscard]] std::size_t size() const noexcept { return deposits_.size(); }
    /// True when the map holds no deposit.
    [[nodiscard]] bool empty() const noexcept { return deposits_.empty(); }

private:
    std::vector<deposit> deposits_;
    kd_tree tree_;
};

} // namespace photon
