add_executable(flarelab_flare_family_tests
    ../support/gpu_test.cpp
    ../gpu/scene_render.cpp
    starburst_test.cpp
    paraxial_ghosts_test.cpp
    screen_ghosts_test.cpp
    anamorphic_test.cpp
    family_views_test.cpp
    starburst_far_field_test.cpp
    diffraction_test.cpp)
target_link_libraries(flarelab_flare_family_tests PRIVATE flarelab_engine flarelab_test_support GTest::gtest_main)
add_dependencies(flarelab_flare_family_tests flarelab_shaders flarelab)
gtest_discover_tests(flarelab_flare_family_tests PROPERTIES LABELS gpu ENVIRONMENT "FLARELAB_VALIDATE=1"
    DISCOVERY_TIMEOUT 60)
