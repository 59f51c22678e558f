# engine/ builds as static libraries, one per layer, so that the layering is enforced by the link line:
#   flarelab_core    - errors, paths, text files (no Vulkan)
#   flarelab_optics  - lenses, paraxial and exact tracing, coatings, ghost reference (no Vulkan)
#   flarelab_scene   - glTF scenes, lights, IES, colour, materials on the CPU (no Vulkan)
#   flarelab_capture - image files (EXR, PNG), capture scripts, contact sheets (no Vulkan)
#   flarelab_engine  - Vulkan device, presenters, renderer, capture; links the others
add_library(flarelab_core STATIC)
target_include_directories(flarelab_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/shaders)
target_compile_definitions(flarelab_core PUBLIC
    FLARELAB_VERSION="${PROJECT_VERSION}" GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_FORCE_RADIANS)
target_compile_definitions(flarelab_core PRIVATE FLARELAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(flarelab_core PUBLIC glm::glm nlohmann_json::nlohmann_json Threads::Threads)
add_subdirectory(core)

add_subdirectory(optics)
add_subdirectory(scene)
add_subdirectory(capture)

add_library(flarelab_engine STATIC)
target_link_libraries(flarelab_engine PUBLIC
    flarelab_core flarelab_optics flarelab_scene flarelab_capture
    Vulkan::Vulkan PkgConfig::GLFW3 OpenEXR::OpenEXR PkgConfig::STB
    PRIVATE PkgConfig::SPIRV_CROSS)
add_subdirectory(gpu)
add_subdirectory(validation)
add_subdirectory(overlay)
add_subdirectory(render)
add_subdirectory(flare)
add_subdirectory(flare_family)
add_subdirectory(bench)
