# ---- photon-bench and photon-accuracy (the performance and accuracy issue) --------------------------
# Built in CI with warnings as errors; run by hand (see docs/performance.md, docs/accuracy.md).
add_executable(photon-bench photon_bench.cpp)
target_link_libraries(photon-bench PRIVATE photon::photon photon_warnings)
target_compile_definitions(photon-bench PRIVATE PHOTON_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")

# ---- mesh-bench (the mesh issue): BVH build time, rays per second, BVH against brute force ----------
# Run by hand: build-dir/bench/mesh-bench (numbers in docs/performance.md, "Meshes").
if(PHOTON_WITH_OPENMESH)
  add_executable(mesh-bench mesh_bench.cpp)
  target_link_libraries(mesh-bench PRIVATE photon::openmesh photon_warnings)
  set(photon_bench_meshes ${CMAKE_CURRENT_BINARY_DIR}/cgal-data/data/meshes)
  if(EXISTS /usr/share/doc/libcgal-dev/data.tar.gz AND NOT EXISTS ${photon_bench_meshes}/bunny00.off)
    file(ARCHIVE_EXTRACT INPUT /usr/share/doc/libcgal-dev/data.tar.gz
         DESTINATION ${CMAKE_CURRENT_BINARY_DIR}/cgal-data
         PATTERNS data/meshes/elephant.off data/meshes/pig.stl data/meshes/bunny00.off)
  endif()
  target_compile_definitions(mesh-bench PRIVATE PHOTON_CGAL_MESHES_DIR="${photon_bench_meshes}")
endif()

add_executable(photon-accuracy accuracy.cpp)
target_link_libraries(photon-accuracy PRIVATE photon::photon photon_warnings)
target_compile_definitions(photon-accuracy PRIVATE PHOTON_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")

# ---- map-bench (the photon-map issue): photon's kd-tree against Jensen's heap tree, nanoflann and
# brute force, and the radiance estimate's bias and variance. nanoflann is a benchmark-only
# dependency (Debian's libnanoflann-dev): the library never includes it.
# Run by hand: build-dir/bench/map-bench (numbers in docs/performance.md, "Photon maps").
find_package(nanoflann CONFIG)
if(nanoflann_FOUND)
  add_executable(map-bench map_bench.cpp)
  target_link_libraries(map-bench PRIVATE photon::photon nanoflann::nanoflann photon_warnings)
  target_compile_definitions(map-bench PRIVATE PHOTON_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
else()
  message(STATUS "photon: nanoflann not found, map-bench is not built")
endif()

# ---- sppm-bench (the SPPM issue): RMSE against iterations (log-log slope), the caustic seen in the
# mirror, 1 against 2 threads. Run by hand: build-dir/bench/sppm-bench (docs/rendering.md, "SPPM").
add_executable(sppm-bench sppm_bench.cpp)
target_link_libraries(sppm-bench PRIVATE photon::photon photon_warnings)
target_compile_definitions(sppm-bench PRIVATE PHOTON_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
