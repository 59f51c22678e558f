target_sources(flarelab_engine PRIVATE
    camera.cpp
    mesh.cpp
    gpu_scene.cpp
    renderer.cpp
    shadow_view.cpp
    image_compare.cpp
    demo_scene.cpp
    scene_setup.cpp
    sun_visibility.cpp
    session.cpp)
