#pragma once
// Running an example or benchmark program as a user does, for the tests of tests/examples/: its
// exit status and what it printed.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <sys/wait.h>

namespace photon::test {

/// What a run of a program gave.
struct run_result {
    int status; ///< the exit status, -1 if it did not exit
    std::string out, err;
};

/// The bytes of a file ("" if it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Runs `program arguments` through the shell, its stdout and stderr kept in dir/stdout and
/// dir/stderr (dir is made if missing).
inline run_result run(const std::string& program, const std::string& arguments,
                      const std::filesystem::path& dir) {
    std::filesystem::create_directories(dir);
    const std::string command = program + " " + arguments + " >" + (dir / "stdout").string() +
                                " 2>" + (dir / "stderr").string();
    const int raw = std::system(command.c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(dir / "stdout"), slurp(dir / "stderr")};
}

/// A fresh, empty-to-be folder in the temporary folder (removed if it is there).
inline std::filesystem::path scratch(const std::string& name) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(dir);
    return dir;
}

} // namespace photon::test
