# The OpenMesh extension's tests. CGAL's exact kernel is used in one translation unit only
# (test_cgal_oracle.cpp): each such TU costs ~14 s and 0.8 GB to compile.
find_package(CGAL CONFIG REQUIRED)

photon_add_test(test_mesh
  test_triangle.cpp test_bvh.cpp test_watertight.cpp test_io.cpp test_loader.cpp test_bad_files.cpp
  test_grammar.cpp
  test_cgal_oracle.cpp test_trace.cpp
  LIBS photon::openmesh CGAL::CGAL)

# Real meshes from Debian's libcgal-demo, when it is installed (CI installs it); the tests that
# use them WARN and skip otherwise.
set(photon_cgal_data /usr/share/doc/libcgal-dev/data.tar.gz)
set(photon_cgal_meshes ${CMAKE_CURRENT_BINARY_DIR}/cgal-data/data/meshes)
if(EXISTS ${photon_cgal_data} AND NOT EXISTS ${photon_cgal_meshes}/cactus.off)
  file(ARCHIVE_EXTRACT INPUT ${photon_cgal_data} DESTINATION ${CMAKE_CURRENT_BINARY_DIR}/cgal-data
       PATTERNS data/meshes/sphere.off data/meshes/cactus.off)
endif()
target_compile_definitions(test_mesh PRIVATE PHOTON_CGAL_MESHES_DIR="${photon_cgal_meshes}")

# GCC 12 with -fsanitize=address,undefined at -O3 reports -Wmaybe-uninitialized inside CGAL's
# Epic_converter (a std::pair<Ray_3, bool>) and OpenMesh's PropertyT::push_back (a default
# VectorT): false positives in the libraries' code, inlined into ours. Only there, only then.
if(PHOTON_SANITIZE)
  target_compile_options(test_mesh PRIVATE -Wno-maybe-uninitialized)
endif()

# The Embree backend's tests, where Embree 3 was found (its own executable: test_mesh never
# includes Embree). CGAL's exact kernel is the oracle here too.
if(PHOTON_WITH_EMBREE)
  photon_add_test(test_mesh_embree test_embree.cpp LIBS photon::embree CGAL::CGAL)
  target_compile_definitions(test_mesh_embree PRIVATE PHOTON_CGAL_MESHES_DIR="${photon_cgal_meshes}")
  if(PHOTON_SANITIZE) # the same CGAL Epic_converter false positive as test_mesh's, above
    target_compile_options(test_mesh_embree PRIVATE -Wno-maybe-uninitialized)
  endif()
endif()
