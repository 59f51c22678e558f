# libFuzzer targets, one per reader of outside data (docs/HARDENING.md). Each target's seed corpus lies in
# corpus/<target>/ (the project's own files and every reproducer of a finding); text formats have a
# dictionary <format>.dict. `ctest -L sanitize` replays every corpus once under ASan + UBSan.
set(fuzz_corpus_dir ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

# flarelab_fuzz(NAME SOURCE EXT LIBRARIES...): target fuzz_NAME with FLARELAB_FUZZ_EXT=EXT, and its replay.
function(flarelab_fuzz name source ext)
    add_executable(fuzz_${name} ${source})
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_compile_definitions(fuzz_${name} PRIVATE FLARELAB_FUZZ_EXT="${ext}" FLARELAB_REPO_DIR="${CMAKE_SOURCE_DIR}")
    target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
    # -runs=0: run every file of the corpus once, mutate nothing; any report fails the test.
    add_test(NAME fuzz_replay_${name} COMMAND fuzz_${name} -runs=0 ${fuzz_corpus_dir}/${name})
    set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS sanitize TIMEOUT 300)
endfunction()

flarelab_fuzz(lens_native fuzz_lens.cpp ".lens" flarelab_optics)
flarelab_fuzz(lens_zemax fuzz_lens.cpp ".zmx" flarelab_optics)
flarelab_fuzz(lens_pbrt fuzz_lens.cpp ".dat" flarelab_optics)
flarelab_fuzz(lens_csv fuzz_lens.cpp ".csv" flarelab_optics)
flarelab_fuzz(ies fuzz_ies.cpp ".ies" flarelab_scene)
flarelab_fuzz(json fuzz_json.cpp ".json" flarelab_core)
flarelab_fuzz(capture_script fuzz_capture_script.cpp ".json" flarelab_capture)
flarelab_fuzz(gltf fuzz_gltf.cpp ".gltf" flarelab_scene)
flarelab_fuzz(glb fuzz_gltf.cpp ".glb" flarelab_scene)
flarelab_fuzz(env_hdr fuzz_environment.cpp ".hdr" flarelab_scene flarelab_capture)
flarelab_fuzz(env_exr fuzz_environment.cpp ".exr" flarelab_scene flarelab_capture)
# The aperture field is GPU-free code of the flare library: built here from its source alone.
flarelab_fuzz(aperture_png fuzz_aperture_png.cpp ".png" flarelab_capture)
target_sources(fuzz_aperture_png PRIVATE ${CMAKE_SOURCE_DIR}/engine/flare/aperture.cpp)
