if(TARGET photon-shoot)
  photon_add_test(test_examples shoot_test.cpp)
  target_compile_definitions(test_examples PRIVATE PHOTON_SHOOT="$<TARGET_FILE:photon-shoot>")
  add_dependencies(test_examples photon-shoot)
endif()

# photon-shoot on bad mesh files (its own target: shoot_test.cpp is edited on another branch).
if(TARGET photon-shoot AND TARGET photon::openmesh)
  photon_add_test(test_mesh_errors mesh_errors_test.cpp)
  target_compile_definitions(test_mesh_errors PRIVATE PHOTON_SHOOT="$<TARGET_FILE:photon-shoot>")
  add_dependencies(test_mesh_errors photon-shoot)
endif()
