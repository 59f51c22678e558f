add_executable(flarelab_scene_tests)
target_sources(flarelab_scene_tests PRIVATE
    color_temperature_test.cpp
    dfg_test.cpp
    exposure_test.cpp
    gltf_test.cpp
    ies_test.cpp
    light_units_test.cpp)
target_link_libraries(flarelab_scene_tests PRIVATE flarelab_scene flarelab_test_support GTest::gtest_main)
gtest_discover_tests(flarelab_scene_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
