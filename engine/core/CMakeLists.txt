target_sources(flarelab_core PRIVATE
    error.cpp
    paths.cpp
    text_file.cpp)
