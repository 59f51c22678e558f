add_executable(flarelab_bench_tests
    ../support/gpu_test.cpp
    image_error_test.cpp
    bench_methods_test.cpp
    bench_cli_test.cpp)
target_link_libraries(flarelab_bench_tests PRIVATE flarelab_engine flarelab_test_support GTest::gtest_main)
add_dependencies(flarelab_bench_tests flarelab flarelab_shaders)
gtest_discover_tests(flarelab_bench_tests PROPERTIES LABELS gpu ENVIRONMENT "FLARELAB_VALIDATE=1"
    DISCOVERY_TIMEOUT 60)
