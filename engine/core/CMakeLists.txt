target_sources(flarelab_core PRIVATE
    colorimetry.cpp
    error.cpp
    json_doc.cpp
    paths.cpp
    text_file.cpp)
