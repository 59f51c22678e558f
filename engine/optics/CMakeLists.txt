# Optics: lens model, importers, paraxial analysis, exact tracing, coatings, ghosts, reference. No Vulkan.
add_library(flarelab_optics STATIC)
target_link_libraries(flarelab_optics PUBLIC flarelab_core)
target_sources(flarelab_optics PRIVATE
    lens.cpp
    paraxial.cpp)
