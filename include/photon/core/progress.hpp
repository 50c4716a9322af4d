#pragma once
/// \file
/// `progress_bar`: a one-line bar redrawn in place with '\r'. It shows nothing until the run has
/// taken `delay` (a second by default), redraws at most ten times a second, and stays silent when
/// disabled; the caller decides that (photon-shoot disables it when stderr is not a terminal).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

namespace photon {

/// A progress bar on a C stream.
class progress_bar {
public:
    using clock = std::chrono::steady_clock;

    progress_bar(std::FILE* out, bool enabled, clock::duration delay = std::chrono::seconds(1))
        : out_(out), enabled_(enabled && out != nullptr), delay_(delay), start_(clock::now()) {}
    progress_bar(const progress_bar&) = delete;
    progress_bar& operator=(const progress_bar&) = delete;
    ~progress_bar() { finish(); }

    /// Shows `label` and `fraction` (0 to 1) done.
    void update(const std::string& label, double fraction) {
        if (!enabled_) return;
        const auto now = clock::now();
        if (now - start_ < delay_ || (drawn_ && now - last_ < std::chrono::milliseconds(100))) return;
        last_ = now;
        drawn_ = true;
        constexpr int width = 30;
        fraction = std::clamp(fraction, 0.0, 1.0);
        const int filled = static_cast<int>(fraction * width);
        std::string bar(static_cast<std::size_t>(filled), '#');
        bar.append(static_cast<std::size_t>(width - filled), '.');
        const double seconds = std::chrono::duration<double>(now - start_).count();
        const int n = std::fprintf(out_, "\r%-8s [%s] %3d%%  %.1f s ", label.c_str(), bar.c_str(),
                                   static_cast<int>(fraction * 100.0), seconds);
        longest_ = std::max(longest_, n - 1); // the line's length, without its '\r'
        std::fflush(out_);
    }

    /// Erases the bar if it was drawn.
    void finish() noexcept {
        if (!drawn_) return;
        std::fprintf(out_, "\r%*s\r", longest_, ""); // blanks the longest line drawn
        std::fflush(out_);
        drawn_ = false;
    }

private:
    std::FILE* out_;
    bool enabled_;
    clock::duration delay_;
    clock::time_point start_;
    clock::time_point last_{};
    bool drawn_ = false;
    int longest_ = 0;
};

} // namespace photon
