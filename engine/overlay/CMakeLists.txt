target_sources(flarelab_engine PRIVATE
    overlay.cpp)
