add_executable(flarelab_fault_tests capture_faults_test.cpp)
target_link_libraries(flarelab_fault_tests PRIVATE flarelab_capture flarelab_test_support GTest::gtest_main)
add_dependencies(flarelab_fault_tests flarelab)
gtest_discover_tests(flarelab_fault_tests PROPERTIES LABELS "gpu;faults" ENVIRONMENT "FLARELAB_VALIDATE=1"
    TIMEOUT 900 DISCOVERY_TIMEOUT 60)
