// Photon files, all-or-nothing output, and pictures through the camera (the camera itself:
// tests/scene/camera_test.cpp).
#include <photon/io/output_files.hpp>
#include <photon/io/photon_file.hpp>
#include <photon/io/picture.hpp>
#include <photon/store/storage.hpp>

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

using photon::dvec3;

// Its own namespace: the test executable is one translation unit (a unity build) with the other
// sources, whose file-local helpers have the same names.
namespace io_test {
namespace {
std::filesystem::path fresh_dir(const std::string& name) {
    const auto dir = std::filesystem::temp_directory_path() / ("photon-io-test-" + name);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}
} // namespace

TEST_CASE("a photon file is one 'x y z' line a photon and reads back exactly", "[io]") {
    photon::contiguous_storage photons;
    photons.push_back(photon::photon_t({0.1, -0.2, 3e-7}, {0, 1, 0}));
    photons.push_back(photon::photon_t({1.0 / 3.0, 1e300, -0.0}, {0, 1, 0}));
    std::ostringstream out;
    photon::write_positions(out, photons);
    CHECK(out.str() == "0.1 -0.2 3e-07\n0.3333333333333333 1e+300 -0\n");
    const auto back = photon::parse_positions(out.str(), "p.txt");
    REQUIRE(back.size() == 2);
    CHECK(back[0] == photons[0].position());
    CHECK(back[1] == photons[1].position());
}

TEST_CASE("a malformed photon line is named by file, line and column", "[io]") {
    auto message = [](const std::string& text) {
        try {
            (void)photon::parse_positions(text, "p.txt");
        } catch (const photon::parse_error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    CHECK(message("1 2 3\n4 5 x\n") == "p.txt:2:5: expected a number for z, got 'x'");
    CHECK(message("+1 2 +-3\n") == "p.txt:1:6: expected a number for z, got '+-3'"); // "+1" is 1; "+-3" no number
    CHECK(message("1 2 3\n4 5\n") == "p.txt:2:4: expected 3 numbers 'x y z', got 2");
    CHECK(message("1 2 3\n\n") == "p.txt:2:1: expected 3 numbers 'x y z', got 0 (empty line)");
    CHECK(message("1 2 3 4\n") == "p.txt:1:7: expected the end of the line after 'x y z', got '4'");
    CHECK(message("nan 2 3\n") == "p.txt:1:1: expected a finite number for x, got 'nan'");
    CHECK(message("1 2 3") == "no error"); // the last newline may be missing
    CHECK(message("") == "no error");
}

TEST_CASE("output_files writes all files or none", "[io]") {
    const auto dir = fresh_dir("all-or-none");
    {
        photon::output_files files;
        files.write(dir / "a.txt", "one\n");
        files.write(dir / "b.txt", "two\n");
        CHECK_FALSE(std::filesystem::exists(dir / "a.txt")); // nothing in place before commit
    } // abandoned: no commit
    CHECK(std::filesystem::is_empty(dir));
    try {
        photon::output_files files;
        files.write(dir / "a.txt", "one\n");
        files.write(dir / "missing-folder" / "b.txt", "two\n"); // fails
        files.commit();
    } catch (const std::runtime_error& e) {
        CHECK_THAT(e.what(), Catch::Contains("cannot write"));
    }
    CHECK(std::filesystem::is_empty(dir)); // the first file's temporary is gone too
    photon::output_files files;
    files.write(dir / "a.txt", "one\n");
    files.commit();
    std::ifstream in(dir / "a.txt");
    std::string line;
    std::getline(in, line);
    CHECK(line == "one");
    std::filesystem::remove_all(dir);
}

TEST_CASE("a picture draws photons where the camera sees them", "[picture]") {
    photon::camera view;
    view.width = 11;
    view.height = 11;
    view.world_width = 10;
    view.world_height = 10;
    view.viewpoint = {5, 5, 10};
    photon::photon_picture picture(view);
    CHECK(picture.add({5, 5, -10}, {1, 0, 0}));  // the centre
    CHECK(picture.add({0, 10, 0}, {0, 1, 0}));   // the top-left pixel
    CHECK_FALSE(picture.add({50, 5, 0}, {1, 1, 1})); // outside the picture
    const photon::raster image = picture.render();
    REQUIRE(image.rgb.size() == 11 * 11 * 3);
    const auto pixel = [&](int column, int row) {
        const std::size_t i = 3 * (std::size_t(row) * 11 + std::size_t(column));
        return dvec3(image.rgb[i], image.rgb[i + 1], image.rgb[i + 2]);
    };
    CHECK(pixel(5, 5) == dvec3(255, 0, 0));
    CHECK(pixel(0, 0) == dvec3(0, 255, 0));
    CHECK(pixel(1, 1) == dvec3(0, 0, 0));
}

TEST_CASE("output_files replaces earlier files, and refuses a folder in the way before moving any", "[io]") {
    const auto dir = fresh_dir("replace");
    {
        std::ofstream(dir / "a.txt") << "old a\n";
        std::ofstream(dir / "b.txt") << "old b\n";
    }
    {
        photon::output_files files;
        files.write(dir / "a.txt", "new a\n");
        files.write(dir / "b.txt", "new b\n");
        files.commit();
    }
    std::string line;
    std::ifstream(dir / "a.txt") >> line;
    CHECK(line == "new");
    CHECK_FALSE(std::filesystem::exists(dir / "a.txt.previous"));

    std::filesystem::create_directories(dir / "c.txt");
    photon::output_files files;
    files.write(dir / "a.txt", "newer a\n");
    files.write(dir / "c.txt", "c\n"); // the temporary c.txt.partial is fine; c.txt is a folder
    CHECK_THROWS_WITH(files.commit(), Catch::Contains("something other than a file is in the way"));
    files.discard();
    std::string content;
    std::getline(std::ifstream(dir / "a.txt"), content);
    CHECK(content == "new a"); // untouched
    std::size_t entries = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        (void)e;
        ++entries;
    }
    CHECK(entries == 3); // a.txt, b.txt, the c.txt folder: no temporaries left
    std::filesystem::remove_all(dir);
}

TEST_CASE("read_positions reads a file that cannot seek, such as a pipe", "[io]") {
    const auto dir = fresh_dir("fifo");
    const auto fifo = dir / "photons.fifo";
    REQUIRE(std::system(("mkfifo " + fifo.string()).c_str()) == 0);
    // A writer in the background; the read below opens the other end.
    REQUIRE(std::system(("printf '1 2 3\\n4 5 6\\n' > " + fifo.string() + " &").c_str()) == 0);
    const auto back = photon::read_positions(fifo);
    REQUIRE(back.size() == 2);
    CHECK(back[1] == dvec3(4, 5, 6));
    std::filesystem::remove_all(dir);
}

} // namespace io_test
