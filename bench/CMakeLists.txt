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
  # The Embree side of the table, where Embree 3 was found (photon::embree): one translation unit
  # or its stand-in, so that mesh_bench.cpp itself never includes Embree.
  if(PHOTON_WITH_EMBREE)
    target_sources(mesh-bench PRIVATE mesh_bench_embree.cpp)
    target_link_libraries(mesh-bench PRIVATE photon::embree)
  else()
    target_sources(mesh-bench PRIVATE mesh_bench_no_embree.cpp)
  endif()
endif()

# ---- mesh-accuracy (the mesh issue): each mesh backend against CGAL's exact kernel ------------------
# Run by hand; its mesh.csv is the fourth panel of docs/images/accuracy.png (docs/accuracy.md).
if(PHOTON_WITH_OPENMESH AND PHOTON_WITH_CGAL)
  find_package(CGAL CONFIG QUIET)
  if(CGAL_FOUND)
    add_executable(mesh-accuracy mesh_accuracy.cpp)
    target_link_libraries(mesh-accuracy PRIVATE photon::openmesh CGAL::CGAL photon_warnings)
    target_compile_definitions(mesh-accuracy PRIVATE PHOTON_CGAL_MESHES_DIR="${photon_bench_meshes}")
    if(PHOTON_WITH_EMBREE)
      target_sources(mesh-accuracy PRIVATE mesh_bench_embree.cpp)
      target_link_libraries(mesh-accuracy PRIVATE photon::embree)
    else()
      target_sources(mesh-accuracy PRIVATE mesh_bench_no_embree.cpp)
    endif()
  endif()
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

# ---- render-bench (the rendering issue): error against time of the photon map and light tracing
# against a long light-traced reference on the caustic scene, and the render stage on 1 and 2
# threads. Run by hand: build-dir/bench/render-bench --out render-results; then
# python3 bench/plot_rendering.py render-results docs/images/rendering-error-time.png.
add_executable(render-bench render_bench.cpp)
target_link_libraries(render-bench PRIVATE photon::photon photon_warnings)
target_compile_definitions(render-bench PRIVATE PHOTON_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")

# ---- sppm-bench (the SPPM issue): RMSE against iterations (log-log slope), the caustic seen in the
# mirror, 1 against 2 threads. Run by hand: build-dir/bench/sppm-bench (docs/rendering.md, "SPPM").
add_executable(sppm-bench sppm_bench.cpp)
target_link_libraries(sppm-bench PRIVATE photon::photon photon_warnings)
target_compile_definitions(sppm-bench PRIVATE PHOTON_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")

# ---- sppm-threads-bench (the SPPM issue's 2 threads >= 1.8x one): 1 against 2 threads, median wall
# and processor time, and the per-stage profile. Run by hand: build-dir/bench/sppm-threads-bench.
add_executable(sppm-threads-bench sppm_threads_bench.cpp)
target_link_libraries(sppm-threads-bench PRIVATE photon::photon photon_warnings)
target_compile_definitions(sppm-threads-bench PRIVATE PHOTON_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")

# ---- mpi-bench (the MPI issue): the sharded photon pass, 2 ranks against 1; MPI ping-pong ----------
# Run by hand: bench/mpi_scaling.sh (figures in docs/performance.md, "Past one machine").
if(PHOTON_WITH_MPI)
  add_executable(mpi-bench mpi_bench.cpp)
  target_link_libraries(mpi-bench PRIVATE photon::mpi photon_warnings)
  target_compile_definitions(mpi-bench PRIVATE PHOTON_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
endif()

# ---- sppm-shard-probe (issue 12): the sharded SPPM iteration's processor time against one
# process's, stage by stage, in one thread (no MPI). Run by hand: build-dir/bench/sppm-shard-probe
# [--again] (docs/performance.md, "Where the rest goes").
add_executable(sppm-shard-probe sppm_shard_probe.cpp)
target_link_libraries(sppm-shard-probe PRIVATE photon::photon photon_warnings)
target_compile_definitions(sppm-shard-probe PRIVATE PHOTON_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
