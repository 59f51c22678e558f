add_executable(flarelab
    main.cpp
    cmd_bench.cpp
    cmd_bench_flare.cpp
    cmd_devices.cpp
    cmd_frame.cpp
    cmd_flare.cpp
    frame_session.cpp
    flare_hook.cpp
    cmd_capture_script.cpp
    cmd_lens.cpp
    cmd_reference.cpp
    cmd_validation.cpp
    viewer.cpp
    viewer_camera.cpp
    viewer_keys.cpp
    viewer_overlay.cpp)
target_link_libraries(flarelab PRIVATE flarelab_engine CLI11::CLI11)
target_compile_options(flarelab PRIVATE -Wno-deprecated-declarations)
add_dependencies(flarelab flarelab_shaders)
