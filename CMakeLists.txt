cmake_minimum_required(VERSION 3.25)
project(sandray VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(SANDRAY_TESTS "Build the test suite" ON)
option(SANDRAY_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SANDRAY_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

# Warnings as errors for the project's own code, in one place.
add_library(sandray_warnings INTERFACE)
add_library(sandray::warnings ALIAS sandray_warnings)
target_compile_options(sandray_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror -Wno-unused-parameter)

# Functions and loops on cache-line boundaries in every build but Debug: otherwise a change to one file
# moves the code of others and their speed with it. Adding an #include to image_sampler.cpp made
# sandboxed renders 5-7% slower (bench/scenes/aa.mi at 1536 x 1152, `samples 2 2` 1.60 s to 1.71 s,
# `samples 1 3` 1.08 s to 1.15 s, medians of 5) in code it does not touch (Renderer::sampleLight,
# ShaderHost::invoke); with these flags both builds took 1.60-1.61 s and 1.07-1.08 s.
add_compile_options($<$<NOT:$<CONFIG:Debug>>:-falign-functions=64> $<$<NOT:$<CONFIG:Debug>>:-falign-loops=32>)

if(SANDRAY_SANITIZE OR SANDRAY_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SANDRAY_FUZZ)
  # Coverage instrumentation for all of the project's code, not only the fuzz target.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(embree 3.13 REQUIRED)   # target: embree (Debian 12 has Embree 3)
find_package(TBB REQUIRED)
find_package(OpenImageIO 2.4 REQUIRED)
# Debian 12's OpenImageIO target names /usr/include/opencv4, which exists only with OpenCV's
# headers installed; the renderer does not need them (see ../shared/DEPS.md).
get_target_property(_oiio_includes OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
list(FILTER _oiio_includes EXCLUDE REGEX "opencv4")
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_includes}")
find_package(OpenEXR 3.1 REQUIRED)   # target: OpenEXR::OpenEXR (the image file module)
find_package(PNG REQUIRED)           # target: PNG::PNG (the image file module)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFI REQUIRED IMPORTED_TARGET libffi)

add_subdirectory(sdk)
add_subdirectory(plugins)
add_subdirectory(kernel)
add_subdirectory(sandbox)
add_subdirectory(sdk/tools)
add_subdirectory(bench)
add_subdirectory(examples/shaders)
add_subdirectory(base_shaders)

if(SANDRAY_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
