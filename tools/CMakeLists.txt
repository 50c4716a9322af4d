# Tools. photon-check judges photon files written by any implementation against the library's own
# spec run; it decides whether a photon lies on a surface with CGAL's exact kernel, so it is built
# only with PHOTON_WITH_CGAL. Its logic is a static library (photon_check_core), which the tests in
# tests/check drive directly; surfaces.cpp is its only CGAL translation unit.
if(NOT PHOTON_WITH_CGAL)
  return()
endif()
find_package(CGAL CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)

add_library(photon_check_core STATIC
  photon-check/check.cpp photon-check/diagnosis.cpp photon-check/report.cpp photon-check/surfaces.cpp)
target_include_directories(photon_check_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/photon-check)
target_link_libraries(photon_check_core PUBLIC photon::photon PRIVATE CGAL::CGAL photon_warnings)

add_executable(photon-check photon-check/main.cpp)
target_link_libraries(photon-check PRIVATE photon_check_core CLI11::CLI11 photon_warnings)
