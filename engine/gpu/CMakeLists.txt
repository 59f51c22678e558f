target_sources(flarelab_engine PRIVATE
    vk_check.cpp
    context.cpp
    resources.cpp
    barriers.cpp
    descriptor_arena.cpp
    device_support.cpp
    pipelines.cpp
    presenter_headless.cpp
    presenter_window.cpp
    frame_loop.cpp
    timestamps.cpp
    descriptor_limits.cpp
    shader_reflection.cpp)
target_compile_definitions(flarelab_engine PRIVATE
    FLARELAB_GLSLANG="${GLSLANG_VALIDATOR}"
    FLARELAB_SHADER_SOURCE_DIR="${CMAKE_SOURCE_DIR}/shaders")
