photon_add_test(test_render film_test.cpp photon_map_test.cpp image_file_test.cpp light_trace_test.cpp convergence_test.cpp
                sppm_test.cpp sppm_shard_test.cpp hash_grid_test.cpp)
if(PHOTON_WITH_OPENEXR)
  target_link_libraries(test_render PRIVATE photon::openexr)
  target_compile_definitions(test_render PRIVATE PHOTON_TEST_WITH_OPENEXR=1)
endif()
