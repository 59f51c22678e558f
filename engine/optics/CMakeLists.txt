# Optics: lens model, importers, paraxial analysis, exact tracing, coatings, ghosts, reference. No Vulkan.
add_library(flarelab_optics STATIC)
target_link_libraries(flarelab_optics PUBLIC flarelab_core)
target_sources(flarelab_optics PRIVATE
    coating.cpp
    ghost_magnification.cpp
    ghosts.cpp
    lens.cpp
    lens_catalogue.cpp
    lens_draw.cpp
    lens_io.cpp
    lens_io_csv.cpp
    lens_io_native.cpp
    lens_io_pbrt.cpp
    lens_io_zemax.cpp
    paraxial.cpp
    reference.cpp
    spectrum.cpp
    trace.cpp)
