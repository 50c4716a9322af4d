#pragma once
/// \file
/// `add_photon_files`: the three photon files of a run, DIR/caustic, DIR/global and DIR/photons
/// (caustic photons, global photons, both: caustic first), as text (`.txt`, the spec's `x y z`
/// lines, photon_file.hpp), binary PLY (`.ply`, ply.hpp) or both, added to an `output_plan` as
/// jobs of `photon_file_chunk` photons each, so they are formatted in parallel; photons.txt
/// reuses the caustic and global text pieces (each line is formatted once). The PLY records are
/// streamed pieces (output_plan.hpp): packed again for each file as it is written, into a buffer
/// of ~0.85 MB the writer reuses, since packing a record (~5 ns) costs less than keeping 52 MB of
/// records in fresh pages (a page fault each 4 KiB) and copying them to the kernel from memory
/// rather than from the cache.
/// photon-shoot and photon-bench both write their files through it.
#include <photon/io/output_plan.hpp>
#include <photon/io/photon_file.hpp>
#include <photon/io/ply.hpp>

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace photon {

/// Photons a formatting job takes: ~0.75 MB of text, a few ms, so 2 threads balance well.
inline constexpr std::size_t photon_file_chunk = 16384;

/// Which photon files to write, and what the PLY headers say.
struct photon_file_options {
    bool text = true;                  ///< DIR/{caustic,global,photons}.txt
    bool ply = false;                  ///< DIR/{caustic,global,photons}.ply
    std::vector<std::string> comments; ///< PLY comment lines (e.g. the scene and seed), before the kind
};

namespace detail {

/// Adds a piece for each chunk of `photons`; `Format(photons, begin, end, out)` writes at most
/// `bytes_each` bytes a photon. `streamed`: made while each file is written (output_plan.hpp),
/// else by a formatting job, once.
template <class Photons, class Format>
std::vector<output_plan::piece_id> add_chunks(output_plan& plan, const Photons& photons, std::size_t bytes_each,
                                              Format format, bool streamed) {
    std::vector<output_plan::piece_id> ids;
    for (std::size_t begin = 0; begin < photons.size(); begin += photon_file_chunk) {
        const std::size_t end = std::min(photons.size(), begin + photon_file_chunk);
        const auto make = [&photons, begin, end, format](char* out) { return format(photons, begin, end, out); };
        const std::size_t most = (end - begin) * bytes_each;
        ids.push_back(streamed ? plan.add_streamed_piece(most, make)
                               : plan.add_piece([make, most](output_piece& piece) {
                                     char* const out = piece.reserve(most);
                                     piece.grow(static_cast<std::size_t>(make(out) - out));
                                 }));
    }
    return ids;
}

} // namespace detail

/// Adds DIR/{caustic,global,photons}.txt and/or .ply to `plan`. `caustic` and `global` (anything
/// with `size()` and `operator[]` giving photon_t-like objects) must outlive `plan.run`.
template <class Photons>
void add_photon_files(output_plan& plan, const std::filesystem::path& dir, const Photons& caustic,
                      const Photons& global, const photon_file_options& options = {}) {
    using ids = std::vector<output_plan::piece_id>;
    const auto both = [](ids first, const ids& second) {
        first.insert(first.end(), second.begin(), second.end());
        return first;
    };
    if (options.text) {
        const auto lines = [](const Photons& p, std::size_t b, std::size_t e, char* out) {
            return format_position_lines(p, b, e, out);
        };
        const ids c = detail::add_chunks(plan, caustic, max_position_line, lines, false);
        const ids g = detail::add_chunks(plan, global, max_position_line, lines, false);
        plan.add_file(dir / "caustic.txt", c);
        plan.add_file(dir / "global.txt", g);
        plan.add_file(dir / "photons.txt", both(c, g));
    }
    if (options.ply) {
        const auto records = [](const Photons& p, std::size_t b, std::size_t e, char* out) {
            return format_ply_records(p, b, e, out);
        };
        const auto header = [&](std::size_t count, const std::string& kind) {
            std::vector<std::string> comments = options.comments;
            comments.push_back(kind);
            return plan.add_piece([text = ply_header(count, comments)](output_piece& piece) { piece.append(text); });
        };
        const ids c = detail::add_chunks(plan, caustic, ply_record_size, records, true);
        const ids g = detail::add_chunks(plan, global, ply_record_size, records, true);
        plan.add_file(dir / "caustic.ply", both({header(caustic.size(), "caustic photons")}, c));
        plan.add_file(dir / "global.ply", both({header(global.size(), "global photons")}, g));
        plan.add_file(dir / "photons.ply",
                      both(both({header(caustic.size() + global.size(),
                                        "caustic and global photons: the first " + std::to_string(caustic.size()) +
                                            " caustic, the other " + std::to_string(global.size()) + " global")},
                                c),
                           g));
    }
}

} // namespace photon
