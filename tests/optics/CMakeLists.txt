add_executable(flarelab_optics_tests)
target_sources(flarelab_optics_tests PRIVATE
    coating_test.cpp
    extended_asphere_test.cpp
    ghosts_test.cpp
    glass_test.cpp
    lens_io_test.cpp
    lens_io_extended_test.cpp
    paraxial_test.cpp
    reference_test.cpp
    trace_test.cpp)
target_link_libraries(flarelab_optics_tests PRIVATE flarelab_optics flarelab_test_support GTest::gtest_main)
gtest_discover_tests(flarelab_optics_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
