# The rest of the flare family (docs/FLARE_FAMILY.md): starburst, screen-space ghosts, anamorphic streaks.
find_package(glslang CONFIG REQUIRED)
target_sources(flarelab_engine PRIVATE
    flare_sources.cpp
    visibility.cpp
    fft_vkfft.cpp
    starburst.cpp
    diffraction.cpp
    paraxial_ghosts.cpp
    screen_ghosts.cpp
    anamorphic.cpp
    paraxial_compare.cpp
    traced_ghost.cpp
    flare_family.cpp)
# VkFFT is header-only with static functions and many warnings: one translation unit (see fft_vkfft.cpp),
# warnings off there.
set_source_files_properties(fft_vkfft.cpp PROPERTIES COMPILE_OPTIONS -w)
target_link_libraries(flarelab_engine PRIVATE glslang::glslang glslang::SPIRV
    glslang::glslang-default-resource-limits)
