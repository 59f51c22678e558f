cmake_minimum_required(VERSION 3.25)
project(flarelab VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FLARELAB_BUILD_TESTS "Build the test suite" ON)
# Hardening builds (docs/HARDENING.md), each in its own build folder:
#   FLARELAB_SANITIZE  AddressSanitizer + UndefinedBehaviorSanitizer on everything; only the CPU-only tests
#                      (core, optics, scene, capture) are added, they need no GPU.
#   FLARELAB_FUZZ      the libFuzzer targets of tests/fuzz and their corpus replays (ctest -L sanitize);
#                      clang only, implies FLARELAB_SANITIZE.
option(FLARELAB_SANITIZE "Build with ASan + UBSan and only the CPU-only tests" OFF)
option(FLARELAB_FUZZ "Build the libFuzzer targets (clang), implies FLARELAB_SANITIZE" OFF)
set(FLARELAB_CLI_EXE "" CACHE FILEPATH "The flarelab program that tests running the CLI use (default: this build's)")
if(FLARELAB_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
        message(FATAL_ERROR "FLARELAB_FUZZ needs clang (libFuzzer): CC=clang CXX=clang++ cmake ...")
    endif()
    set(FLARELAB_SANITIZE ON)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(FLARELAB_SHADER_DIR ${CMAKE_BINARY_DIR}/shaders)

find_package(Vulkan REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GLFW3 REQUIRED IMPORTED_TARGET glfw3)
find_package(glm REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(TinyGLTF REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
# Descriptor bindings read from the shaders' SPIR-V (engine/gpu/shader_reflection.h).
pkg_check_modules(SPIRV_CROSS REQUIRED IMPORTED_TARGET spirv-cross-c-shared)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)

# -Wno-missing-field-initializers: Vulkan structs are zero-initialised by `VkFoo info{VK_STRUCTURE_TYPE_FOO}`.
add_compile_options(-Wall -Wextra -Wno-missing-field-initializers)
if(FLARELAB_SANITIZE)
    # Any report ends the process (no recovery), so a test or a replay cannot pass over one.
    add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
    add_link_options(-fsanitize=address,undefined)
    if(FLARELAB_FUZZ)
        add_compile_options(-fsanitize=fuzzer-no-link) # coverage of the libraries for libFuzzer
    endif()
endif()

add_subdirectory(shaders)
add_subdirectory(engine)
add_subdirectory(app)
if(FLARELAB_BUILD_TESTS)
    enable_testing()
    find_package(GTest REQUIRED)
    add_subdirectory(tests)
endif()
