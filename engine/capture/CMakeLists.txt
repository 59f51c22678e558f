# Capture files without Vulkan: images (EXR, PNG) written atomically, capture scripts, contact sheets.
# Its own library so that the sanitizer build and the fuzz targets need no GPU code.
add_library(flarelab_capture STATIC)
target_link_libraries(flarelab_capture PUBLIC flarelab_core OpenEXR::OpenEXR PkgConfig::STB)
target_sources(flarelab_capture PRIVATE
    atomic_file.cpp
    background_writer.cpp
    frame_range.cpp
    image_io.cpp
    script.cpp
    contact_sheet.cpp)
