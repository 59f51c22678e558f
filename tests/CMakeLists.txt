# Test binaries, one per engine library, each labelled for `ctest -L`:
#   unit  - GPU-free tests (optics, scene parsing, capture files, command line)
#   gpu   - tests that render on Vulkan, run with the Khronos validation layer on; any message fails them
#   farm  - captures through scripts/slurm_capture.sh on a one-node Slurm cluster the tests start (farm/)
# CLI tests run build/bin/flarelab as a user would (tests/support/run_cli.h).
include(GoogleTest)

add_library(flarelab_test_support STATIC support/run_cli.cpp)
target_include_directories(flarelab_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(flarelab_test_support PUBLIC
    FLARELAB_EXE="$<TARGET_FILE:flarelab>"
    FLARELAB_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    FLARELAB_REPO_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(flarelab_test_support PUBLIC GTest::gtest)

add_subdirectory(cli)
add_subdirectory(capture)
add_subdirectory(bench)
add_subdirectory(gpu)
add_subdirectory(flare)
add_subdirectory(flare_family)
add_subdirectory(optics)
add_subdirectory(overlay)
add_subdirectory(scene)
add_subdirectory(validation)
add_subdirectory(farm)
