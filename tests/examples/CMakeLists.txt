if(TARGET photon-shoot)
  photon_add_test(test_examples shoot_test.cpp)
  target_compile_definitions(test_examples PRIVATE PHOTON_SHOOT="$<TARGET_FILE:photon-shoot>")
  add_dependencies(test_examples photon-shoot)
endif()
if(TARGET photon-shoot AND TARGET photon-maps)
  photon_add_test(test_examples_maps photon_maps_test.cpp)
  target_compile_definitions(test_examples_maps PRIVATE PHOTON_SHOOT="$<TARGET_FILE:photon-shoot>"
                                                        PHOTON_MAPS="$<TARGET_FILE:photon-maps>")
  add_dependencies(test_examples_maps photon-shoot photon-maps)
endif()
# bench/ is added after tests/, so its targets are named, not tested for.
if(PHOTON_BUILD_BENCH)
  photon_add_test(test_bench_arguments bench_arguments_test.cpp)
  target_compile_definitions(test_bench_arguments PRIVATE
    PHOTON_BENCH="$<TARGET_FILE:photon-bench>" PHOTON_ACCURACY="$<TARGET_FILE:photon-accuracy>"
    PHOTON_RENDER_BENCH="$<TARGET_FILE:render-bench>" PHOTON_SPPM_BENCH="$<TARGET_FILE:sppm-bench>"
    PHOTON_SPPM_THREADS_BENCH="$<TARGET_FILE:sppm-threads-bench>")
  add_dependencies(test_bench_arguments photon-bench photon-accuracy render-bench sppm-bench sppm-threads-bench)
endif()
# photon-shoot on bad mesh files.
if(TARGET photon-shoot AND TARGET photon::openmesh)
  photon_add_test(test_mesh_errors mesh_errors_test.cpp)
  target_compile_definitions(test_mesh_errors PRIVATE PHOTON_SHOOT="$<TARGET_FILE:photon-shoot>")
  add_dependencies(test_mesh_errors photon-shoot)
endif()
if(TARGET photon-render)
  photon_add_test(test_examples_render photon_render_test.cpp photon_render_light_trace_test.cpp
                  photon_render_sppm_test.cpp)
  target_compile_definitions(test_examples_render PRIVATE PHOTON_RENDER="$<TARGET_FILE:photon-render>")
  add_dependencies(test_examples_render photon-render)
endif()
