#pragma once
/// \file
/// `output_plan`: a program's output files made in parallel, all or nothing. A file is a list of
/// pieces written end to end; each piece is made by one job (format photons 16384 to 49152 at a
/// time, draw and encode a picture, ...), and a piece may belong to several files (photons.txt is
/// caustic.txt's pieces then global.txt's). `run` makes every piece on the threads asked, in the
/// order the jobs were added (so add the longest first: the short ones fill in around them), then
/// writes every file to its temporary through `output_files::write_all`, the largest first; the
/// caller commits. Which thread makes which piece is left to chance, but every piece is made by
/// one job into its own buffer and each file is its pieces in order, so the bytes do not depend
/// on the number of threads. A streamed piece (`add_streamed_piece`) is not made by `make` but
/// while each file that holds it is written, into that writer's reused buffer
/// (`output_files::piece`): for bytes cheaper to make again than to keep.
#include <photon/core/parallel.hpp>
#include <photon/io/output_files.hpp>

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <deque>
#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string_view>
#include <utility>
#include <vector>

namespace photon {

/// Bytes a job makes: grown without being zeroed first, so formatting into it costs no extra pass.
class output_piece {
public:
    /// Room for `extra` more bytes at `end()`; a pointer to them. Call `grow` after writing them.
    [[nodiscard]] char* reserve(std::size_t extra) {
        if (size_ + extra > capacity_) {
            const std::size_t capacity = std::max(size_ + extra, 2 * capacity_);
            auto bigger = std::make_unique_for_overwrite<char[]>(capacity);
            if (size_ > 0) std::memcpy(bigger.get(), bytes_.get(), size_);
            bytes_ = std::move(bigger);
            capacity_ = capacity;
        }
        return bytes_.get() + size_;
    }
    /// Counts `n` bytes written at the pointer `reserve` gave as part of the piece.
    void grow(std::size_t n) noexcept { size_ += std::min(n, capacity_ - size_); }
    /// Appends `bytes`.
    void append(std::string_view bytes) {
        if (bytes.empty()) return; // memcpy's pointers must not be null, even for no bytes
        std::memcpy(reserve(bytes.size()), bytes.data(), bytes.size());
        size_ += bytes.size();
    }
    /// The bytes so far.
    [[nodiscard]] std::string_view view() const noexcept { return {bytes_.get(), size_}; }

private:
    std::unique_ptr<char[]> bytes_;
    std::size_t size_ = 0;
    std::size_t capacity_ = 0;
};

/// Output files made of pieces that jobs make, in parallel.
class output_plan {
public:
    /// A piece, by the order it was added.
    using piece_id = std::size_t;
    /// A job: writes one piece's bytes into the piece it is given.
    using job = std::function<void(output_piece&)>;

    /// Adds a job; jobs start in the order they are added. Whatever it reads must outlive `run`.
    piece_id add_piece(job make) {
        jobs_.push_back(std::move(make));
        return jobs_.size() - 1;
    }

    /// Adds a piece made while each file that holds it is written: `make(out)` writes at most
    /// `most` bytes at `out` and returns their end, the same bytes every call, from any thread.
    piece_id add_streamed_piece(std::size_t most, output_files::maker make) {
        jobs_.push_back({});
        streamed_.resize(jobs_.size());
        streamed_.back() = {.bytes = {}, .most = most, .make = std::move(make)};
        return jobs_.size() - 1;
    }

    /// Adds a file: `pieces` end to end.
    void add_file(std::filesystem::path target, std::vector<piece_id> pieces) {
        for (const piece_id p : pieces)
            if (p >= jobs_.size()) throw std::invalid_argument("output_plan: no such piece");
        files_.push_back({std::move(target), std::move(pieces)});
    }

    /// The files added so far, in order.
    [[nodiscard]] std::vector<std::filesystem::path> targets() const {
        std::vector<std::filesystem::path> out;
        for (const auto& f : files_) out.push_back(f.target);
        return out;
    }

    /// Makes every piece and writes every file's temporary into `files`, on `threads` threads
    /// (0: all); `files.commit()` then puts them in place. The first failure of any job or write
    /// is rethrown after every thread has stopped (the temporaries go with `files`).
    void run(output_files& files, unsigned threads) {
        make(threads);
        write(files, threads);
    }

    /// The first half of `run`: makes every piece, on `threads` threads (0: all).
    void make(unsigned threads) {
        pieces_ = std::deque<output_piece>(jobs_.size()); // one buffer a job: no two threads share one
        parallel_for(jobs_.size(), threads, 1, [&](std::size_t begin, std::size_t end) {
            for (std::size_t k = begin; k < end; ++k)
                if (jobs_[k]) jobs_[k](pieces_[k]); // a streamed piece has no job: it is made at writing
        });
    }

    /// The second half of `run`: writes every file's temporary into `files` from the pieces
    /// `make` made, on `threads` threads (0: all), then frees the pieces.
    void write(output_files& files, unsigned threads) {
        if (pieces_.size() != jobs_.size()) throw std::logic_error("output_plan: write before make");
        std::vector<output_files::contents> contents;
        for (const auto& f : files_) {
            output_files::contents c{f.target, {}};
            for (const piece_id p : f.pieces) {
                if (p < streamed_.size() && streamed_[p].make) c.pieces.push_back(streamed_[p]);
                else c.pieces.push_back({.bytes = pieces_[p].view()});
            }
            contents.push_back(std::move(c));
        }
        files.write_all(contents, threads);
        pieces_.clear();
    }

private:
    struct file {
        std::filesystem::path target;
        std::vector<piece_id> pieces;
    };
    std::vector<job> jobs_;
    std::vector<file> files_;
    std::deque<output_piece> pieces_; // what `make` made, until `write` has written it
    std::vector<output_files::piece> streamed_; // by piece id: the streamed pieces' makers
};

} // namespace photon
