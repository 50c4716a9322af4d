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

# ---- png-bench (the output issue): the PNG encoders Debian has, on photon-shoot's pictures ----------
# Built only where libpng, libspng (libspng-dev) and stb are all found; never required.
find_package(PNG QUIET)
find_path(PHOTON_SPNG_INCLUDE_DIR spng.h)
find_library(PHOTON_SPNG_LIBRARY spng)
find_path(PHOTON_BENCH_STB_DIR stb_image_write.h PATH_SUFFIXES stb)
find_library(PHOTON_BENCH_STB_LIBRARY stb)
if(PNG_FOUND AND PHOTON_SPNG_INCLUDE_DIR AND PHOTON_SPNG_LIBRARY AND PHOTON_BENCH_STB_DIR AND PHOTON_BENCH_STB_LIBRARY)
  add_executable(png-bench png_bench.cpp)
  target_include_directories(png-bench SYSTEM PRIVATE ${PHOTON_SPNG_INCLUDE_DIR} ${PHOTON_BENCH_STB_DIR})
  target_link_libraries(png-bench PRIVATE photon::photon photon_warnings PNG::PNG ${PHOTON_SPNG_LIBRARY}
                        ${PHOTON_BENCH_STB_LIBRARY})
  target_compile_definitions(png-bench PRIVATE PHOTON_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
endif()
