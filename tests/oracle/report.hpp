#pragma once
/// \file
/// The oracle's figures: printed (WARN, so they show in `ctest -V`) and, when the environment
/// variable PHOTON_ORACLE_REPORT names a file, appended to it as Markdown table rows (the figures
/// in docs/conformance.md come from there).
#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <string>

namespace photon::oracle {

inline void report_row(const std::string& row) {
    WARN(row);
    if (const char* path = std::getenv("PHOTON_ORACLE_REPORT")) {
        std::ofstream out(path, std::ios::app);
        out << row << '\n';
    }
}

} // namespace photon::oracle
