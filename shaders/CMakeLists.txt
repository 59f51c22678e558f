# GLSL -> SPIR-V at build time into build/shaders, with included headers tracked through depfiles.
set(FLARELAB_SHADERS
    fullscreen.vert
    sky.frag
    mesh.vert
    mesh.frag
    tonemap.frag
    pbr.vert
    pbr.frag
    shadow.vert
    shadow.frag
    overlay.vert
    overlay.frag
    image_compare.frag
    test_flat.vert
    test_flat.frag
    test_out_of_bounds.comp
    flare_trace.comp
    flare_plan.comp
    flare_alloc.comp
    flare_area.comp
    flare_ghost.vert
    flare_ghost.frag
    flare_splat.comp
    flare_level_colour.comp
    flare_resolve.frag
    flare_composite.frag)

# The flare family (engine/flare_family, docs/FLARE_FAMILY.md).
list(APPEND FLARELAB_SHADERS
    starburst_spectrum.comp
    starburst_filter.comp
    screen_ghost_visibility.vert
    screen_ghost_visibility.frag
    screen_ghost_sprite.vert
    screen_ghost_sprite.frag
    anamorphic_prefilter.comp
    anamorphic_blur.comp
    anamorphic_composite.frag
    diffraction_pack.comp
    diffraction_downsample.comp
    diffraction_multiply.comp
    diffraction_unpack.comp)

# The same shaders again with debug information (glslang -g) into build/shaders-debug: GPU-assisted validation
# names the GLSL file and line of an out-of-bounds access from it (FLARELAB_SHADER_DIR=build/shaders-debug,
# docs/GPU.md).
set(FLARELAB_SHADER_DEBUG_DIR ${CMAKE_BINARY_DIR}/shaders-debug)
set(spirv_outputs)
foreach(shader ${FLARELAB_SHADERS})
    set(source ${CMAKE_CURRENT_SOURCE_DIR}/${shader})
    # Compute shaders as SPIR-V 1.5: glslang's SPIR-V 1.6 uses LocalSizeId, which needs maintenance4.
    set(target_env vulkan1.3)
    if(shader MATCHES "\\.comp$")
        set(target_env vulkan1.2)
    endif()
    foreach(variant release debug)
        if(variant STREQUAL "release")
            set(dir ${FLARELAB_SHADER_DIR})
            set(debug_flag)
        else()
            set(dir ${FLARELAB_SHADER_DEBUG_DIR})
            set(debug_flag -g)
        endif()
        set(output ${dir}/${shader}.spv)
        add_custom_command(
            OUTPUT ${output}
            COMMAND ${CMAKE_COMMAND} -E make_directory ${dir}
            COMMAND ${GLSLANG_VALIDATOR} --target-env ${target_env} ${debug_flag} -I${CMAKE_CURRENT_SOURCE_DIR}
                    --depfile ${output}.d -o ${output} ${source}
            DEPENDS ${source}
            DEPFILE ${output}.d
            COMMENT "glslang ${debug_flag} ${shader}"
            VERBATIM)
        list(APPEND spirv_outputs ${output})
    endforeach()
endforeach()
add_custom_target(flarelab_shaders ALL DEPENDS ${spirv_outputs})
