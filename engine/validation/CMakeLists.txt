# Validation against Blender Cycles (CPU only, no Vulkan): the script exporter, running Blender, converting
# its EXR, and image comparison. The Blender script body lives in scripts/cycles/build_scene.py and is
# embedded here at configure time.
set(FLARELAB_CYCLES_BODY ${CMAKE_SOURCE_DIR}/scripts/cycles/build_scene.py)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${FLARELAB_CYCLES_BODY})
file(READ ${FLARELAB_CYCLES_BODY} FLARELAB_CYCLES_BODY_TEXT)
configure_file(cycles_script_body.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/cycles_script_body.cpp @ONLY)
target_sources(flarelab_engine PRIVATE
    compare.cpp
    cycles_export.cpp
    cycles_run.cpp
    ${CMAKE_CURRENT_BINARY_DIR}/cycles_script_body.cpp)
