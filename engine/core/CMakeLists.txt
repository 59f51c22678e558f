target_sources(flarelab_core PRIVATE
    colorimetry.cpp
    error.cpp
    paths.cpp
    text_file.cpp)
