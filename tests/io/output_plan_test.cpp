// Output in parallel: output_plan's files are their pieces end to end whatever the thread count,
// a failure anywhere leaves nothing behind, and add_photon_files' text files are the bytes the
// serial writer (write_positions) gives.
#include <photon/io/output_plan.hpp>
#include <photon/io/photon_file.hpp>
#include <photon/io/photon_files.hpp>
#include <photon/store/storage.hpp>

#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

// Its own namespace: the test executable is one translation unit (a unity build) with the other
// sources, whose file-local helpers have the same names.
namespace plan_test {
namespace {

// `prefix` then `k` (appended, not `operator+`: GCC 12 warns falsely on "f" + std::to_string(k)).
std::string numbered(std::string prefix, int k) {
    prefix += std::to_string(k);
    return prefix;
}

std::filesystem::path fresh_dir(const std::string& name) {
    const auto dir = std::filesystem::temp_directory_path() / ("photon-plan-test-" + name);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

std::string read_bytes(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t entries(const std::filesystem::path& dir) {
    std::size_t n = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir)) n += e.exists() ? 1 : 0;
    return n;
}

// Photons with irrational coordinates of every magnitude, so the text has lines of many lengths.
photon::contiguous_storage photons(std::size_t n, double shift) {
    photon::contiguous_storage out;
    for (std::size_t i = 0; i < n; ++i) {
        const double x = std::sqrt(double(i) + shift);
        photon::photon_t p({x, -1.0 / (x + 1.0), std::pow(10.0, double(i % 40) - 20.0) * x},
                           {0.0, 0.0, -1.0}, photon::dvec3(100.0 / (1.0 + double(i % 7))));
        p.stick(p.position(), std::uint32_t(i % 5));
        out.push_back(p);
    }
    return out;
}

} // namespace

TEST_CASE("output_plan: each file is its pieces in order, on any number of threads", "[io][plan]") {
    // Piece k is k+1 copies of a letter, then its index: sizes from 1 byte to ~2 KB, so threads
    // finish pieces in a different order from the one the files list them in. Every third piece
    // is streamed (made while each of its files is written, into the writer's reused buffer):
    // its maker must run once for each file that holds it, the made pieces never.
    constexpr std::size_t n = 300;
    const auto piece_text = [](std::size_t k) {
        std::string text(k * 7 % 2000 + 1, char('a' + k % 26));
        text += std::to_string(k);
        return text;
    };
    const auto dir = fresh_dir("order");
    std::string expected_all, expected_odd_reversed;
    for (std::size_t k = 0; k < n; ++k) expected_all += piece_text(k);
    for (std::size_t k = n; k-- > 0;)
        if (k % 2 == 1) expected_odd_reversed += piece_text(k);
    for (const unsigned threads : {1u, 2u, 3u, 8u}) {
        INFO("threads " << threads);
        fresh_dir("order");
        photon::output_plan plan;
        std::vector<photon::output_plan::piece_id> all, odd_reversed;
        std::vector<std::atomic<int>> calls(n);
        for (std::size_t k = 0; k < n; ++k)
            if (k % 3 == 2)
                all.push_back(plan.add_streamed_piece(piece_text(k).size() + 3, [&piece_text, &calls, k](char* out) {
                    ++calls[k];
                    const std::string text = piece_text(k);
                    return std::copy(text.begin(), text.end(), out);
                }));
            else
                all.push_back(plan.add_piece([&piece_text, &calls, k](photon::output_piece& p) {
                    ++calls[k];
                    const std::string text = piece_text(k);
                    // Half the pieces through reserve/grow, half through append.
                    if (k % 2 == 0) {
                        char* out = p.reserve(text.size() + 100);
                        std::copy(text.begin(), text.end(), out);
                        p.grow(text.size());
                    } else {
                        p.append(text.substr(0, 1));
                        p.append(text.substr(1));
                    }
                }));
        for (std::size_t k = n; k-- > 0;)
            if (k % 2 == 1) odd_reversed.push_back(all[k]);
        plan.add_file(dir / "all.txt", all);
        plan.add_file(dir / "odd.txt", odd_reversed);
        plan.add_file(dir / "empty.txt", {});
        photon::output_files files;
        plan.run(files, threads);
        CHECK_FALSE(std::filesystem::exists(dir / "all.txt")); // not before commit
        files.commit();
        CHECK(read_bytes(dir / "all.txt") == expected_all);
        CHECK(read_bytes(dir / "odd.txt") == expected_odd_reversed);
        CHECK(std::filesystem::file_size(dir / "empty.txt") == 0);
        CHECK(entries(dir) == 3);
        for (std::size_t k = 0; k < n; ++k) {
            INFO("piece " << k);
            CHECK(calls[k] == (k % 3 == 2 ? (k % 2 == 1 ? 2 : 1) : 1)); // streamed: once a file
        }
    }
    std::filesystem::remove_all(dir);
}

TEST_CASE("output_plan: a failing job or write leaves no file and no temporary", "[io][plan]") {
    const auto dir = fresh_dir("failure");
    for (const unsigned threads : {1u, 2u}) {
        INFO("threads " << threads);
        {
            photon::output_plan plan;
            for (int k = 0; k < 50; ++k) {
                const auto id = plan.add_piece([k](photon::output_piece& p) {
                    if (k == 37) throw std::runtime_error("job 37 fails");
                    p.append("bytes");
                });
                plan.add_file(dir / numbered("f", k), {id});
            }
            photon::output_files files;
            CHECK_THROWS_WITH(plan.run(files, threads), "job 37 fails");
        }
        CHECK(entries(dir) == 0);
        {
            photon::output_plan plan;
            const auto id = plan.add_piece([](photon::output_piece& p) { p.append(std::string(100000, 'x')); });
            for (int k = 0; k < 6; ++k) plan.add_file(dir / numbered("g", k), {id});
            plan.add_file(dir / "no-such-folder" / "h", {id}); // its temporary cannot be created
            photon::output_files files;
            CHECK_THROWS_WITH(plan.run(files, threads), Catch::Contains("cannot write"));
        }
        CHECK(entries(dir) == 0);
        {
            photon::output_plan plan;
            const auto id = plan.add_piece([](photon::output_piece& p) { p.append("made"); });
            for (int k = 0; k < 8; ++k) {
                const auto streamed = plan.add_streamed_piece(4, [k](char* out) -> char* {
                    if (k == 5) throw std::runtime_error("streamed piece 5 fails");
                    return std::copy_n("made", 4, out);
                });
                plan.add_file(dir / numbered("s", k), {id, streamed});
            }
            photon::output_files files;
            CHECK_THROWS_WITH(plan.run(files, threads), "streamed piece 5 fails");
        }
        CHECK(entries(dir) == 0);
    }
    photon::output_plan plan;
    CHECK_THROWS_AS(plan.add_file(dir / "x", {0}), std::invalid_argument); // no piece 0 yet
    plan.add_file(dir / "y", {plan.add_piece([](photon::output_piece& p) { p.append("y"); })});
    {
        photon::output_files files;
        CHECK_THROWS_AS(plan.write(files, 1), std::logic_error); // the pieces are not made yet
    }
    CHECK(entries(dir) == 0);
    std::filesystem::remove_all(dir);
}

TEST_CASE("add_photon_files writes the spec's text files, the bytes of the serial writer", "[io][plan]") {
    // Counts across the chunk size (one short chunk, exactly one chunk, several and a rest, none).
    const std::size_t chunk = photon::photon_file_chunk;
    const auto dir = fresh_dir("text");
    for (const auto& [nc, ng] : std::vector<std::pair<std::size_t, std::size_t>>{
             {5, 0}, {chunk, 1}, {2 * chunk + 17, chunk - 1}, {0, 0}}) {
        const auto caustic = photons(nc, 0.5), global = photons(ng, 1e6);
        std::ostringstream c, g;
        photon::write_positions(c, caustic);
        photon::write_positions(g, global);
        for (const unsigned threads : {1u, 2u, 5u}) {
            INFO(nc << " caustic, " << ng << " global, threads " << threads);
            photon::output_plan plan;
            photon::add_photon_files(plan, dir, caustic, global);
            photon::output_files files;
            plan.run(files, threads);
            files.commit();
            CHECK(read_bytes(dir / "caustic.txt") == c.str());
            CHECK(read_bytes(dir / "global.txt") == g.str());
            CHECK(read_bytes(dir / "photons.txt") == c.str() + g.str());
            CHECK(entries(dir) == 3); // no .ply unless asked
            CHECK(photon::read_positions(dir / "photons.txt").size() == nc + ng);
        }
    }
    std::filesystem::remove_all(dir);
}

} // namespace plan_test
