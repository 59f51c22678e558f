# Test binaries, one per engine library, each labelled for `ctest -L`:
#   unit  - GPU-free tests (optics, scene parsing, capture files, command line)
#   gpu   - tests that render on Vulkan, run with the Khronos validation layer on; any message fails them
#   faults - captures killed, a full disk, folders without permissions (faults/; also gpu)
#   farm  - captures through scripts/slurm_capture.sh on a one-node Slurm cluster the tests start (farm/)
# CLI tests run build/bin/flarelab as a user would (tests/support/run_cli.h).
include(GoogleTest)

add_library(flarelab_test_support STATIC support/run_cli.cpp)
target_include_directories(flarelab_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
if(FLARELAB_CLI_EXE)
    set(cli_exe "${FLARELAB_CLI_EXE}")
else()
    set(cli_exe "$<TARGET_FILE:flarelab>")
endif()
target_compile_definitions(flarelab_test_support PUBLIC
    FLARELAB_EXE="${cli_exe}"
    FLARELAB_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    FLARELAB_REPO_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(flarelab_test_support PUBLIC GTest::gtest)

if(FLARELAB_SANITIZE)
    # The CPU-only tests under ASan + UBSan (their CLI cases run FLARELAB_CLI_EXE), and the fuzz replays.
    add_subdirectory(capture)
    add_subdirectory(optics)
    add_subdirectory(scene)
    if(FLARELAB_FUZZ)
        add_subdirectory(fuzz)
    endif()
    return()
endif()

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
add_subdirectory(faults)
