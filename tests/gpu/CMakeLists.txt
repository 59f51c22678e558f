add_executable(flarelab_gpu_tests
    ../support/gpu_test.cpp
    triangle_test.cpp
    validation_test.cpp
    demo_scene_test.cpp
    capture_cli_test.cpp
    window_test.cpp
    scene_render.cpp
    lighting_test.cpp
    materials_test.cpp
    ies_gpu_test.cpp
    gltf_scenes_test.cpp
    overlay_test.cpp
    capture_script_test.cpp
    reference_compare_test.cpp
    sun_visibility_test.cpp
    device_limits_cli_test.cpp
    descriptor_limits_test.cpp
    shader_reflection_test.cpp
    subgroup_size_test.cpp
    barriers_test.cpp
    gpu_assisted_test.cpp
    device_support_test.cpp)
target_link_libraries(flarelab_gpu_tests PRIVATE flarelab_engine flarelab_test_support GTest::gtest_main)
add_dependencies(flarelab_gpu_tests flarelab flarelab_shaders)
gtest_discover_tests(flarelab_gpu_tests PROPERTIES LABELS gpu ENVIRONMENT "FLARELAB_VALIDATE=1"
    DISCOVERY_TIMEOUT 60)
