// photon-render --method sppm as a user runs it: a run stopped by Ctrl-C (SIGINT) leaves its last
// complete image, never a half-written one, and that image is bit for bit the image of a run of
// that many iterations (keyed streams, fixed-order merge: render/sppm.hpp); --checkpoint writes
// along the way; bad SPPM options exit 2 naming the option, before any work, writing nothing.
#include <catch2/catch.hpp>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;

// Its own namespace: the test executable is one translation unit (a unity build) with the other
// sources, whose file-local helpers have the same names.
namespace sppm_test {
namespace {

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

fs::path scratch(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("photon-render-sppm-test-" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

struct run_result {
    int status;
    std::string out, err;
};

/// Runs photon-render with `arguments` (no shell), stdout and stderr to files in dir; when
/// `interrupt_when` is given, sends SIGINT once that file exists. Returns the exit status.
run_result run(const std::vector<std::string>& arguments, const fs::path& dir, const fs::path& interrupt_when = {}) {
    std::vector<std::string> words{PHOTON_RENDER};
    words.insert(words.end(), arguments.begin(), arguments.end());
    words.emplace_back("--no-progress");
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    const std::string out = (dir / "stdout").string(), err = (dir / "stderr").string();
    const pid_t pid = fork();
    if (pid == 0) {
        const int o = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int e = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        dup2(o, 1);
        dup2(e, 2);
        execv(argv[0], argv.data());
        _exit(127);
    }
    if (!interrupt_when.empty()) {
        const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(120);
        while (!fs::exists(interrupt_when) && std::chrono::steady_clock::now() < give_up)
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        kill(pid, SIGINT);
    }
    int raw = 0;
    waitpid(pid, &raw, 0);
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(dir / "stdout"), slurp(dir / "stderr")};
}

bool any_partial(const fs::path& dir) {
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().string().find(".partial") != std::string::npos) return true;
    return false;
}

const std::string scenes = PHOTON_SCENES_DIR;
const std::vector<std::string> common{scenes + "/cornell-glass.txt", "--method", "sppm", "--width", "24", "--height",
                                      "18", "--photons-per-iteration", "20000", "--radius", "0.3", "--seed", "5"};

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& more) {
    a.insert(a.end(), more.begin(), more.end());
    return a;
}

} // namespace

TEST_CASE("photon-render sppm: Ctrl-C leaves the last complete image, the same bits as a run that long", "[photon-render][sppm]") {
    const fs::path dir = scratch("interrupt");
    // A checkpoint every iteration; SIGINT as soon as the first image is in place.
    const auto r = run(with(common, {"--iterations", "100000", "--checkpoint", "1", "--threads", "2", "--out",
                                     (dir / "stopped.pfm").string()}),
                       dir, dir / "stopped.pfm");
    INFO(r.out << r.err);
    REQUIRE(r.status == 130);
    CHECK_THAT(r.out, Catch::Contains("interrupted"));
    CHECK_FALSE(any_partial(dir));
    const std::string key = "after ";
    const std::size_t at = r.out.rfind(key);
    REQUIRE(at != std::string::npos);
    const int done = std::stoi(r.out.substr(at + key.size()));
    REQUIRE(done >= 1);
    REQUIRE(done < 100000);
    INFO(done << " iterations before the stop");
    // The same image from a run of exactly `done` iterations, on another thread count.
    const fs::path again = scratch("interrupt-again");
    const auto full = run(with(common, {"--iterations", std::to_string(done), "--threads", "1", "--out",
                                        (again / "full.pfm").string()}),
                          again);
    REQUIRE(full.status == 0);
    CHECK(slurp(dir / "stopped.pfm") == slurp(again / "full.pfm"));
    CHECK(slurp(dir / "stopped.png") == slurp(again / "full.png"));
}

TEST_CASE("photon-render sppm: --checkpoint and the final image, the same bytes for 1 and 3 threads, and for --batch 77", "[photon-render][sppm]") {
    const fs::path dir = scratch("checkpoint");
    const auto one = run(with(common, {"--iterations", "3", "--checkpoint", "2", "--threads", "1", "--out",
                                       (dir / "one.pfm").string()}),
                         dir);
    INFO(one.out << one.err);
    REQUIRE(one.status == 0);
    CHECK_THAT(one.out, Catch::Contains("after 3 iterations"));
    CHECK_THAT(one.out, Catch::Contains("s an iteration"));
    const auto three = run(with(common, {"--iterations", "3", "--threads", "3", "--out", (dir / "three.pfm").string()}), dir);
    REQUIRE(three.status == 0);
    CHECK(slurp(dir / "one.pfm") == slurp(dir / "three.pfm"));
    // --batch cuts the photons into other units of work, not other sums: the same bytes.
    const auto batched = run(with(common, {"--iterations", "3", "--threads", "2", "--batch", "77", "--out",
                                           (dir / "batched.pfm").string()}),
                             dir);
    REQUIRE(batched.status == 0);
    CHECK(slurp(dir / "one.pfm") == slurp(dir / "batched.pfm"));
    CHECK(fs::file_size(dir / "one.png") > 0);
    CHECK_FALSE(any_partial(dir));
}

TEST_CASE("photon-render sppm: bad options exit 2, name the option, write nothing", "[photon-render][sppm]") {
    for (const auto& [bad, option] : std::vector<std::pair<std::vector<std::string>, std::string>>{
             {{"--iterations", "0"}, "--iterations"},
             {{"--photons-per-iteration", "0"}, "--photons-per-iteration"},
             {{"--radius", "-1"}, "--radius"},
             {{"--alpha", "1.5"}, "--alpha"},
             {{"--batch", "0"}, "--batch"},
             {{"--checkpoint", "-3"}, "--checkpoint"}}) {
        const fs::path dir = scratch("bad");
        const auto r = run(with(with(common, bad), {"--out", (dir / "x.pfm").string()}), dir);
        INFO(bad[0] << " " << bad[1] << ": " << r.err);
        CHECK(r.status == 2);
        CHECK_THAT(r.err, Catch::Contains(option));
        CHECK_FALSE(fs::exists(dir / "x.pfm"));
        CHECK_FALSE(fs::exists(dir / "x.png"));
    }
}

} // namespace sppm_test
