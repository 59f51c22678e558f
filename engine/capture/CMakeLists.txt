target_sources(flarelab_engine PRIVATE
    atomic_file.cpp
    image_io.cpp
    script.cpp
    contact_sheet.cpp)
