# The exact oracle: the only tests that include CGAL. Two translation units with CGAL (each costs
# ~14 s and 0.8 GB to compile): spheres (Epeck + the with-sqrt kernel), planes (Epeck).
find_package(CGAL CONFIG REQUIRED COMPONENTS Core)

photon_add_test(test_oracle oracle_sphere_test.cpp oracle_plane_test.cpp LIBS CGAL::CGAL CGAL::CGAL_Core)
target_include_directories(test_oracle PRIVATE ${PROJECT_SOURCE_DIR}/tests)
# GCC 12 reports -Wmaybe-uninitialized inside boost::tuple's copy constructor when Epeck's static
# filter converts a Sphere_3 to Epick (CGAL/Epic_converter.h): a false positive in library code.
target_compile_options(test_oracle PRIVATE -Wno-maybe-uninitialized)
