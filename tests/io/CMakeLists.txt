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

# PLY files read back by a second reader that is not ours, Python's plyfile (tests/io/plyfile_check.py):
# header, types and every value against the text files, and corrupted files refused. It runs
# wherever photon-shoot is built; without plyfile (scripts/install-deps puts it in build/venv) it
# fails with a message saying so: never skipped silently.
if(TARGET photon-shoot)
  set(PHOTON_PLYFILE_PYTHON "${PROJECT_SOURCE_DIR}/build/venv/bin/python3" CACHE FILEPATH
      "A Python with plyfile and numpy, for the test io.plyfile (scripts/install-deps makes build/venv)")
  add_test(NAME io.plyfile
           COMMAND sh -c "[ -x \"$0\" ] || { echo \"io.plyfile: no Python at $0 (PHOTON_PLYFILE_PYTHON): run scripts/install-deps, which makes build/venv with plyfile\" >&2; exit 1; }; exec \"$0\" \"$@\""
                   ${PHOTON_PLYFILE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/plyfile_check.py $<TARGET_FILE:photon-shoot>
                   ${PHOTON_SCENES_DIR} ${CMAKE_CURRENT_BINARY_DIR}/plyfile-check)
  set_tests_properties(io.plyfile PROPERTIES TIMEOUT 300)
endif()
