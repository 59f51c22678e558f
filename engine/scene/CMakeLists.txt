# Scene on the CPU: glTF loading, lights, IES profiles, colour, camera exposure. No Vulkan.
add_library(flarelab_scene STATIC)
target_link_libraries(flarelab_scene PUBLIC flarelab_core)
target_sources(flarelab_scene PRIVATE
    color_temperature.cpp
    dfg.cpp
    environment.cpp
    exposure.cpp
    gltf_lights.cpp
    gltf_loader.cpp
    gltf_materials.cpp
    gltf_meshes.cpp
    ibl.cpp
    ies.cpp
    mesh_geometry.cpp
    sun.cpp)
# libtinygltf.so carries the tinygltf implementation; images are decoded with libstb's stb_image.
target_link_libraries(flarelab_scene PRIVATE TinyGLTF::TinyGLTF PkgConfig::STB)
