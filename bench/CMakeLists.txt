# ---- photon-bench and photon-accuracy (the performance and accuracy issue) --------------------------
# Built in CI with warnings as errors; run by hand (see docs/performance.md, docs/accuracy.md).
add_executable(photon-bench photon_bench.cpp)
target_link_libraries(photon-bench PRIVATE photon::photon photon_warnings)
target_compile_definitions(photon-bench PRIVATE PHOTON_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
