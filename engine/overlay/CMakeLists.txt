target_sources(flarelab_engine PRIVATE
    overlay.cpp
    lens_panel.cpp
    time_graph.cpp)
