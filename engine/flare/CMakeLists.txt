target_sources(flarelab_engine PRIVATE
    flare_lens.cpp
    flare_camera.cpp
    aperture.cpp
    flare_renderer.cpp
    flare_quality.cpp
    sensor_image.cpp
    compare.cpp
    flare_composite.cpp)
