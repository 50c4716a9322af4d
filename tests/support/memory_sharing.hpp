#pragma once
// A `batch_sharing` group of simulated processes inside one process: rank r is a thread that
// calls `all_gather` through its own member; the bytes travel through memory, behind a barrier.
// It lets the tests (and the ASan build) check the sharded photon pass without MPI. With
// `tickets::shared` the members claim chunks from one atomic counter (as MPI ranks do from
// rank 0's window); the other ticket modes are broken on purpose, for the tests that the pass
// refuses what they hand out.
#include <photon/trace/batch_sharing.hpp>

#include <atomic>
#include <barrier>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace photon::test {

/// How a group hands out chunks (batch_sharing::hands_out_chunks).
enum class tickets {
    none,     ///< it does not: the speed split
    shared,   ///< from one counter, each ticket to one member once
    each_own, ///< broken: every member draws from its own counter (so every member claims every chunk)
    skip_one, ///< broken: the 3rd draw of the group skips a ticket (so one chunk goes to nobody)
};

/// R simulated processes that share photon passes; `sent(r)` counts the bytes rank r sent and
/// `draws(r)` the tickets it drew.
class memory_group {
public:
    memory_group(unsigned ranks, unsigned threads_each, tickets mode = tickets::none)
        : ranks_(ranks), workers_(ranks * threads_each), mode_(mode), slots_(ranks), failures_(ranks), sent_(ranks, 0),
          draws_(ranks, 0), own_(ranks), sync_(static_cast<std::ptrdiff_t>(ranks)) {
        for (unsigned r = 0; r < ranks; ++r) members_.emplace_back(*this, r);
    }
    memory_group(const memory_group&) = delete;
    memory_group& operator=(const memory_group&) = delete;

    /// Rank r's view of the group.
    class member final : public batch_sharing {
    public:
        member(memory_group& g, unsigned r) : group_(&g), rank_(r) {}
        [[nodiscard]] unsigned rank() const noexcept override { return rank_; }
        [[nodiscard]] unsigned ranks() const noexcept override { return group_->ranks_; }
        [[nodiscard]] unsigned workers() const noexcept override { return group_->workers_; }
        [[nodiscard]] bool hands_out_chunks() const noexcept override { return group_->mode_ != tickets::none; }
        [[nodiscard]] std::uint64_t take_ticket() override {
            memory_group& g = *group_;
            ++g.draws_[rank_];
            if (g.mode_ == tickets::each_own) return g.own_[rank_]++;
            const std::uint64_t t = g.counter_.fetch_add(1);
            if (g.mode_ == tickets::skip_one && t == 2) return g.counter_.fetch_add(1);
            return t;
        }
        void all_gather(std::span<const std::byte> mine, std::string_view failure, std::vector<std::byte>& all,
                        std::vector<std::size_t>& sizes) override {
            memory_group& g = *group_;
            g.slots_[rank_].assign(mine.begin(), mine.end());
            g.failures_[rank_] = std::string(failure);
            g.sent_[rank_] += mine.size();
            g.sync_.arrive_and_wait();
            // Every rank reads the same slots, so every rank decides alike.
            unsigned failed = g.ranks_;
            for (unsigned r = 0; r < g.ranks_ && failed == g.ranks_; ++r)
                if (!g.failures_[r].empty()) failed = r;
            std::string message = failed < g.ranks_ ? g.failures_[failed] : std::string();
            if (failed == g.ranks_) {
                all.clear();
                sizes.clear();
                for (const auto& s : g.slots_) {
                    all.insert(all.end(), s.begin(), s.end());
                    sizes.push_back(s.size());
                }
            }
            g.sync_.arrive_and_wait(); // nobody writes a slot again before all have read them
            if (failed < g.ranks_) throw sharing_failure(failed, message);
        }

    private:
        memory_group* group_;
        unsigned rank_;
    };

    [[nodiscard]] member& at(unsigned r) { return members_[r]; }
    [[nodiscard]] std::size_t sent(unsigned r) const { return sent_[r]; }
    [[nodiscard]] std::uint64_t draws(unsigned r) const { return draws_[r]; }
    /// The shared counter's value (tickets drawn by all members).
    [[nodiscard]] std::uint64_t counter() const { return counter_.load(); }

    /// Runs body(rank) on one thread per rank and waits; `errors[r]` is what rank r threw (or null).
    std::vector<std::exception_ptr> run(const std::function<void(unsigned)>& body) {
        std::vector<std::exception_ptr> errors(ranks_);
        {
            std::vector<std::jthread> threads;
            for (unsigned r = 0; r < ranks_; ++r)
                threads.emplace_back([&, r] {
                    try {
                        body(r);
                    } catch (...) {
                        errors[r] = std::current_exception();
                    }
                });
        }
        return errors;
    }

private:
    unsigned ranks_, workers_;
    tickets mode_;
    std::vector<std::vector<std::byte>> slots_;
    std::vector<std::string> failures_;
    std::vector<std::size_t> sent_;
    std::vector<std::uint64_t> draws_; // each written by its member's thread only
    std::vector<std::uint64_t> own_;   // tickets::each_own: each member's counter
    std::atomic<std::uint64_t> counter_{0};
    std::barrier<> sync_;
    std::vector<member> members_;
};

} // namespace photon::test
