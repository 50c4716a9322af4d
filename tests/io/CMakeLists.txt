photon_add_test(test_io io_test.cpp output_plan_test.cpp)

# PLY files read back by a reader that is not ours: OpenMesh's (when the extension is built).
if(TARGET photon::openmesh)
  photon_add_test(test_io_ply ply_test.cpp LIBS photon::openmesh)
  # GCC 12 with sanitizers at -O3 warns inside OpenMesh's inlined property code (see tests/mesh).
  if(PHOTON_SANITIZE)
    target_compile_options(test_io_ply PRIVATE -Wno-maybe-uninitialized)
  endif()
endif()
