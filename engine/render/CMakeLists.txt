target_sources(flarelab_engine PRIVATE
    camera.cpp
    exposure.cpp
    mesh.cpp
    renderer.cpp
    demo_scene.cpp
    session.cpp)
