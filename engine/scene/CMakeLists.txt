# Scene on the CPU: glTF loading, lights, IES profiles, colour, camera exposure. No Vulkan.
add_library(flarelab_scene STATIC)
target_link_libraries(flarelab_scene PUBLIC flarelab_core)
target_sources(flarelab_scene PRIVATE
    cie1931.cpp
    color_temperature.cpp
    dfg.cpp
    environment.cpp
    exposure.cpp
    ies.cpp)
target_link_libraries(flarelab_scene PRIVATE PkgConfig::STB)
