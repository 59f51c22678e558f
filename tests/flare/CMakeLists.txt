add_executable(flarelab_flare_tests
    ../support/gpu_test.cpp
    flare_test_util.cpp
    aperture_test.cpp
    reference_match_test.cpp
    geometry_test.cpp
    stability_test.cpp
    culling_test.cpp
    tracer_match_test.cpp
    splat_test.cpp
    reuse_test.cpp
    device_limits_test.cpp
    exact_buffers_test.cpp)
target_link_libraries(flarelab_flare_tests PRIVATE flarelab_engine flarelab_test_support GTest::gtest_main)
add_dependencies(flarelab_flare_tests flarelab_shaders)
gtest_discover_tests(flarelab_flare_tests PROPERTIES LABELS gpu ENVIRONMENT "FLARELAB_VALIDATE=1"
    DISCOVERY_TIMEOUT 60)
