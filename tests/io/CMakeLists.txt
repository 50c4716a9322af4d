photon_add_test(test_io io_test.cpp output_folder_test.cpp output_plan_test.cpp)

# PLY files read back by a reader that is not ours: OpenMesh's (when the extension is built).
if(TARGET photon::openmesh)
  photon_add_test(test_io_ply ply_test.cpp LIBS photon::openmesh)
  # GCC 12 with sanitizers at -O3 warns inside OpenMesh's inlined property code (see tests/mesh).
  if(PHOTON_SANITIZE)
    target_compile_options(test_io_ply PRIVATE -Wno-maybe-uninitialized)
  endif()
endif()

# photon-shoot --format, as a user runs it.
if(TARGET photon-shoot)
  photon_add_test(test_io_shoot shoot_format_test.cpp)
  target_compile_definitions(test_io_shoot PRIVATE PHOTON_SHOOT="$<TARGET_FILE:photon-shoot>")
  add_dependencies(test_io_shoot photon-shoot)
endif()
