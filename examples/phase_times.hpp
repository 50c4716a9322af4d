#pragma once
// Phase times for the example programs' --timings: the wall-clock and processor time (all threads
// of the process, user + system) of each phase of a run, so the serial share of a run shows phase
// by phase (docs/performance.md, "Whole job, phase by phase"). On one thread a phase's processor
// time is its work. On 2 threads the main thread (which takes part in every parallel loop and
// does every serial step) and the others each have their own processor time: the larger of the
// two bounds the phase's critical path from below whatever the load of the machine, which only
// stretches the wall clock.
#include <chrono>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

namespace photon::examples {

/// Processor time so far of `clock` (CLOCK_PROCESS_CPUTIME_ID: every thread of the process;
/// CLOCK_THREAD_CPUTIME_ID: the calling thread), user + system, in seconds.
[[nodiscard]] inline double processor_seconds(clockid_t clock) noexcept {
    timespec t{};
    if (clock_gettime(clock, &t) != 0) return 0.0;
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

/// A run cut into phases: `mark(name)` ends the phase begun at the previous mark (or at the
/// start: the first phase includes what ran before the log was made, e.g. process start-up).
class phase_log {
public:
    phase_log()
        : wall_(clock::now()), cpu_(processor_seconds(CLOCK_PROCESS_CPUTIME_ID)),
          main_(processor_seconds(CLOCK_THREAD_CPUTIME_ID)) {}

    /// Ends the current phase, named `name`.
    void mark(std::string name) {
        const auto now = clock::now();
        const double cpu = processor_seconds(CLOCK_PROCESS_CPUTIME_ID);
        const double main = processor_seconds(CLOCK_THREAD_CPUTIME_ID);
        phases_.push_back(
            {std::move(name), std::chrono::duration<double>(now - wall_).count(), cpu - cpu_, main - main_});
        wall_ = now;
        cpu_ = cpu;
        main_ = main;
    }

    /// Prints a line a phase to `out`, `phase NAME: W s wall C s cpu M s main` (bench/whole_job.sh
    /// reads it): wall clock, processor time of the process and of the main thread.
    void print(std::FILE* out) const {
        for (const auto& p : phases_)
            std::fprintf(out, "phase %-22s %8.4f s wall %8.4f s cpu %8.4f s main\n", (p.name + ":").c_str(), p.wall,
                         p.cpu, p.main);
    }

private:
    using clock = std::chrono::steady_clock;
    struct phase {
        std::string name;
        double wall;
        double cpu;
        double main;
    };
    clock::time_point wall_;
    double cpu_;
    double main_;
    std::vector<phase> phases_;
};

} // namespace photon::examples
