target_sources(flarelab_engine PRIVATE
    camera.cpp
    mesh.cpp
    gpu_scene.cpp
    renderer.cpp
    hdr_snapshot.cpp
    shadow_view.cpp
    image_compare.cpp
    demo_scene.cpp
    scene_setup.cpp
    sun_visibility.cpp
    session.cpp)
