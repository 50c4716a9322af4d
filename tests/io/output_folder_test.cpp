// photon/io/output_folder.hpp: which folders a run would make, why a folder cannot be written, and
// that checking leaves nothing behind while a failed run's empty folders are removed.
#include <photon/io/output_folder.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {
fs::path fresh(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("photon-output-folder-test-" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

/// `'p'` (built piece by piece: GCC 12's -Wrestrict misfires on `"'" + s + "'"`).
std::string quoted(const fs::path& p) {
    std::string q = p.string();
    q.insert(q.begin(), '\'');
    q.push_back('\'');
    return q;
}

std::vector<std::string> names_in(const fs::path& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
    return out;
}
} // namespace

TEST_CASE("missing_folders lists what create_directories would make, innermost first", "[io][output_folder]") {
    const fs::path dir = fresh("missing");
    CHECK(photon::missing_folders(dir).empty());
    CHECK(photon::missing_folders(dir / "a" / "b" / "c") ==
          std::vector<fs::path>{dir / "a" / "b" / "c", dir / "a" / "b", dir / "a"});
    fs::remove_all(dir);
}

TEST_CASE("output_folder_problem says why a folder cannot be written, and makes nothing", "[io][output_folder]") {
    const fs::path dir = fresh("problem");
    std::ofstream(dir / "file") << "x";
    CHECK_FALSE(photon::output_folder_problem(dir).has_value());
    CHECK_FALSE(photon::output_folder_problem(dir / "new" / "deeper").has_value());
    CHECK(photon::output_folder_problem(dir / "file" / "x") ==
          "cannot make " + quoted(dir / "file" / "x") + ": " + quoted(dir / "file") + " is not a folder");
    CHECK(photon::output_folder_problem(dir / "file") == quoted(dir / "file") + " is not a folder");
    CHECK(photon::output_folder_problem("") == "expected a folder name, got ''");
    CHECK(names_in(dir) == std::vector<std::string>{"file"}); // no probe, no folder left
    fs::remove_all(dir);
}

TEST_CASE("remove_empty_folders removes what a failed run made, and only if empty", "[io][output_folder]") {
    const fs::path dir = fresh("remove");
    const auto made = photon::missing_folders(dir / "a" / "b" / "c");
    fs::create_directories(dir / "a" / "b" / "c");
    photon::remove_empty_folders(made);
    CHECK(names_in(dir).empty());

    fs::create_directories(dir / "a" / "b" / "c");
    std::ofstream(dir / "a" / "b" / "kept") << "x"; // something the run did not make
    photon::remove_empty_folders(made);
    CHECK_FALSE(fs::exists(dir / "a" / "b" / "c"));
    CHECK(fs::exists(dir / "a" / "b" / "kept"));
    fs::remove_all(dir);
}
