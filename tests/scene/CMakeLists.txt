# Scene tests: the scene-file reader, building a scene from it, the camera.
photon_add_test(test_scene parser_test.cpp parser_errors_test.cpp grammar_test.cpp build_test.cpp camera_test.cpp)
