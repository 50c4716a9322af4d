#pragma once
/// \file
/// The folder a program writes its results in, checked before the work: a bad `--out` is found in
/// a moment rather than after an hour of tracing, and a run that is refused or fails leaves no
/// folder behind. Checking makes nothing that stays: the nearest existing folder is probed with a
/// file that is removed at once (the only test that also catches read-only file systems, quotas
/// and access control lists).
#include <cerrno>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <string>
#include <system_error>
#include <vector>

namespace photon {

namespace detail {
/// `'s'`, appended piece by piece: `"'" + s + "'"` trips GCC 12's -Wrestrict false positive.
inline std::string quoted_path(const std::filesystem::path& p) {
    const std::string s = p.string();
    std::string q;
    q.reserve(s.size() + 2);
    q += '\'';
    q += s;
    q += '\'';
    return q;
}
} // namespace detail

/// The folders that `std::filesystem::create_directories(dir)` would make, innermost first.
[[nodiscard]] inline std::vector<std::filesystem::path> missing_folders(
    const std::filesystem::path& dir) {
    std::vector<std::filesystem::path> out;
    std::error_code ec;
    for (std::filesystem::path p = dir; !p.empty() && !std::filesystem::exists(p, ec);
         p = p.parent_path()) {
        if (ec || p == p.parent_path()) break;
        out.push_back(p);
    }
    return out;
}

/// Why files cannot be written in `dir` (made first, with its missing parents, if it does not
/// exist), or nothing if they can. Leaves nothing behind.
[[nodiscard]] inline std::optional<std::string> output_folder_problem(
    const std::filesystem::path& dir) {
    namespace fs = std::filesystem;
    if (dir.empty()) return "expected a folder name, got ''";
    const std::string wanted = detail::quoted_path(dir);
    const auto missing = missing_folders(dir);
    fs::path existing = missing.empty() ? dir : missing.back().parent_path();
    if (existing.empty()) existing = ".";
    std::error_code ec;
    const fs::file_status status = fs::status(existing, ec);
    if (ec) return "cannot look at " + detail::quoted_path(existing) + ": " + ec.message();
    if (!fs::is_directory(status))
        return missing.empty() ? wanted + " is not a folder"
                               : "cannot make " + wanted + ": " + detail::quoted_path(existing) +
                                     " is not a folder";
    // A name no one else uses: a random 64-bit tag.
    std::random_device entropy;
    const std::uint64_t tag = (std::uint64_t(entropy()) << 32) ^ entropy();
    const fs::path probe = existing / (".photon-write-probe-" + std::to_string(tag));
    errno = 0;
    std::ofstream(probe, std::ios::binary) << 'x';
    const int error = errno;
    if (!fs::exists(probe, ec))
        return (missing.empty() ? "cannot write in " + wanted
                                : "cannot make " + wanted + " in " + detail::quoted_path(existing)) +
               (error != 0 ? ": " + std::generic_category().message(error) : std::string());
    fs::remove(probe, ec);
    return std::nullopt;
}

/// Removes those of `made` (from `missing_folders`, innermost first) that are empty: what a run
/// that failed had made. Folders with anything in them stay.
inline void remove_empty_folders(const std::vector<std::filesystem::path>& made) noexcept {
    for (const auto& p : made) {
        std::error_code ec;
        if (!std::filesystem::is_empty(p, ec) || ec) return;
        std::filesystem::remove(p, ec);
    }
}

} // namespace photon
