// R threads as the R processes of a `grid_team` (render/hash_grid.hpp), for the tests: the regions
// are buffers of one hall the threads share, `sync` a barrier over a mutex, and a region grown is
// a new buffer (so that code keeping an address across a growth reads freed memory, which
// AddressSanitizer reports). `region` is a rendezvous whether or not it grows, so a test also
// catches a process that skips one.
#pragma once

#include <photon/render/hash_grid.hpp>

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace photon::test {

/// What the threads of one team share.
class team_hall {
public:
    explicit team_hall(unsigned ranks) : ranks_(ranks) {}

    /// Every thread's `failure` in; returns the first non-empty one (by rank), the same on all.
    std::string meet(unsigned rank, std::string_view failure) {
        std::unique_lock lock(mutex_);
        if (!failure.empty() && (failed_rank_ > rank || first_.empty())) {
            first_ = std::string(failure);
            failed_rank_ = rank;
        }
        const std::uint64_t generation = generation_;
        if (++waiting_ == ranks_) {
            result_ = first_;
            first_.clear();
            failed_rank_ = ranks_;
            waiting_ = 0;
            ++generation_;
            woken_.notify_all();
        } else {
            woken_.wait(lock, [&] { return generation_ != generation; });
        }
        return result_; // not overwritten before every thread has read it: the next meeting needs them all
    }

    /// Region k of at least `bytes`: grown (a new buffer) by the first thread that finds it short.
    std::byte* region(std::size_t k, std::size_t bytes) {
        const std::lock_guard lock(mutex_);
        auto& r = regions_[k]; // k < grid_team::regions: thread_team checks
        if (r.size() * sizeof(line) < bytes) {
            std::vector<line> fresh((bytes + sizeof(line) - 1) / sizeof(line));
            r.swap(fresh);
            ++grown_;
        }
        return reinterpret_cast<std::byte*>(r.data());
    }

    /// Regions grown so far.
    [[nodiscard]] unsigned grown() const {
        const std::lock_guard lock(mutex_);
        return grown_;
    }

private:
    unsigned ranks_;
    mutable std::mutex mutex_;
    std::condition_variable woken_;
    unsigned waiting_ = 0;
    std::uint64_t generation_ = 0;
    std::string first_, result_;
    unsigned failed_rank_ = ~0u;
    struct alignas(64) line { // a region's unit: regions are aligned to 64 bytes
        std::byte bytes[64];
    };
    std::vector<line> regions_[grid_team::regions];
    unsigned grown_ = 0;
};

/// One thread's member of the team.
class thread_team final : public grid_team {
public:
    thread_team(team_hall& hall, unsigned rank, unsigned ranks) : hall_(&hall), rank_(rank), ranks_(ranks) {}
    [[nodiscard]] unsigned rank() const noexcept override { return rank_; }
    [[nodiscard]] unsigned ranks() const noexcept override { return ranks_; }
    [[nodiscard]] std::byte* region(std::size_t k, std::size_t bytes) override {
        if (k >= grid_team::regions) throw std::invalid_argument("thread_team: region " + std::to_string(k));
        // Every thread arrives before one may grow it (no one still reads the old one); a failure
        // passed in by a thread meeting this one here stops it, as shared_team's growth does.
        if (const std::string first = meet({}); !first.empty()) throw std::runtime_error(first);
        std::byte* at = hall_->region(k, bytes);
        (void)meet({}); // and grown before any writes it
        return at;
    }
    void sync(std::string_view failure) override {
        const std::string first = meet(failure);
        if (!first.empty()) throw std::runtime_error(first);
    }

private:
    std::string meet(std::string_view failure) { return hall_->meet(rank_, failure); }
    team_hall* hall_;
    unsigned rank_, ranks_;
};

} // namespace photon::test
