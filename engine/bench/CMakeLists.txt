# The speed-against-accuracy benchmark of the flare (docs/PERFORMANCE.md, "bench flare"): the reference of
# the whole flare image, the methods and their knobs, the sweep and its files, the stability sweep.
target_sources(flarelab_engine PRIVATE
    image_error.cpp
    bench_reference.cpp
    bench_methods.cpp
    flare_bench.cpp
    bench_files.cpp
    stability.cpp)
