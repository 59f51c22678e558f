# Captures on a one-node Slurm cluster (label farm): ctest starts the cluster (slurm-up.sh) and a plain
# reference capture as the setup of the `farm` fixture, and stops the cluster (slurm-down.sh) as its cleanup,
# also when a test failed. slurm-up.sh watches ctest: if ctest is killed before the cleanup runs, the cluster
# stops within a second, and the next slurm-up.sh ends whatever a killed run left by its pid files. The tests
# hold one lock so that they never overlap, and fail where Slurm is not installed (scripts/setup.sh installs it).
set(FARM_DIR ${CMAKE_BINARY_DIR}/farm)

add_test(NAME farm.cluster_up COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm-up.sh ${FARM_DIR}/cluster --watch-parent)
add_test(NAME farm.reference COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/reference.sh $<TARGET_FILE:flarelab>
    ${CMAKE_SOURCE_DIR}/tests/farm/farm_demo.json ${FARM_DIR}/reference)
add_test(NAME farm.cluster_down COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm-down.sh ${FARM_DIR}/cluster)
set_tests_properties(farm.cluster_up farm.reference PROPERTIES FIXTURES_SETUP farm)
set_tests_properties(farm.cluster_down PROPERTIES FIXTURES_CLEANUP farm)
set_tests_properties(farm.cluster_up farm.reference farm.cluster_down PROPERTIES
    LABELS farm RESOURCE_LOCK farm SKIP_RETURN_CODE 77 TIMEOUT 300)
set_tests_properties(farm.reference PROPERTIES ENVIRONMENT FLARELAB_VALIDATE=1)

add_executable(flarelab_farm_tests farm_test.cpp)
target_link_libraries(flarelab_farm_tests PRIVATE flarelab_engine flarelab_test_support GTest::gtest_main)
target_compile_definitions(flarelab_farm_tests PRIVATE FLARELAB_FARM_DIR="${FARM_DIR}")
add_dependencies(flarelab_farm_tests flarelab)
# From the repository root, as a user submits: the jobs find the program through SLURM_SUBMIT_DIR.
gtest_discover_tests(flarelab_farm_tests WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
    PROPERTIES LABELS farm FIXTURES_REQUIRED farm RESOURCE_LOCK farm TIMEOUT 400 DISCOVERY_TIMEOUT 60)
