target_sources(flarelab_engine PRIVATE
    atomic_file.cpp
    frame_range.cpp
    image_io.cpp
    script.cpp
    contact_sheet.cpp)
