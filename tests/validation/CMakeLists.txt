# Validation against Blender Cycles:
#   unit   - the exporter's conversions and the image comparison, without Blender
#   cycles - one small end-to-end Blender render compared with flarelab render (needs blender and a Vulkan
#            device, llvmpipe will do)
add_executable(flarelab_validation_tests exporter_test.cpp compare_test.cpp)
target_link_libraries(flarelab_validation_tests PRIVATE flarelab_engine flarelab_test_support GTest::gtest_main)
gtest_discover_tests(flarelab_validation_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(flarelab_cycles_tests cycles_test.cpp)
target_link_libraries(flarelab_cycles_tests PRIVATE flarelab_engine flarelab_test_support GTest::gtest_main)
target_compile_definitions(flarelab_cycles_tests PRIVATE
    FLARELAB_VALIDATION_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_dependencies(flarelab_cycles_tests flarelab)
gtest_discover_tests(flarelab_cycles_tests PROPERTIES LABELS cycles TIMEOUT 300 DISCOVERY_TIMEOUT 60)
