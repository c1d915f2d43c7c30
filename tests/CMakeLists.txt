find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(sandray_tests
  lexer_test.cpp
  parser_test.cpp
  commands_test.cpp
  database_test.cpp
  echo_test.cpp
  malformed_test.cpp
  acceptance_test.cpp
  command_line_test.cpp
  parameter_block_test.cpp
  plugin_host_test.cpp
  api_spaces_test.cpp
  decl2h_test.cpp
  image_sampler_test.cpp
  render_core_test.cpp
  triangulate_test.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/layouts_params.h
  layout_test.cpp
  api_math_test.cpp
  api_reflection_models_test.cpp
  light_profile_test.cpp
)
target_link_libraries(sandray_tests PRIVATE sandray::session sandray::cli sandray::render_core sandray::warnings GTest::gtest_main)
sandray_exports_shader_api(sandray_tests)
target_compile_definitions(sandray_tests PRIVATE
  SANDRAY_TEST_CASES="${CMAKE_CURRENT_SOURCE_DIR}/cases"
  SANDRAY_ACCEPTANCE="${CMAKE_SOURCE_DIR}/../shared/acceptance"
  SANDRAY_BINARY="$<TARGET_FILE:sandray>")
add_dependencies(sandray_tests sandray test_shaders)

# decl2h_test.cpp compiles the structs sandray-decl2h writes.
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/layouts_params.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
  COMMAND $<TARGET_FILE:sandray-decl2h> -o ${CMAKE_CURRENT_BINARY_DIR}/generated/layouts_params.h
          ${CMAKE_CURRENT_SOURCE_DIR}/decl2h/layouts.mi
  DEPENDS sandray-decl2h ${CMAKE_CURRENT_SOURCE_DIR}/decl2h/layouts.mi
  COMMENT "sandray-decl2h: layouts_params.h")
target_include_directories(sandray_tests PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

# A real shader library for the plugin host tests, built like a third-party one.
add_library(test_shaders MODULE shaders/test_shaders.c shaders/test_shaders_if.cpp shaders/dome_shaders.c
            shaders/geometry_shaders.c)
set_target_properties(test_shaders PROPERTIES PREFIX "" C_STANDARD 99 CXX_STANDARD 17 C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden)
target_link_libraries(test_shaders PRIVATE sandray::sdk)
# Built like a vendor's library: without the project's sanitizers (they would report the
# deliberate crash in t_crash_init before the crash handler could).
target_compile_options(test_shaders PRIVATE -Wall -Wextra -Werror -fno-sanitize=all)
target_link_options(test_shaders PRIVATE -fno-sanitize=all)
target_compile_definitions(sandray_tests PRIVATE
  SANDRAY_TEST_SHADER_DIR="$<TARGET_FILE_DIR:test_shaders>"
  SANDRAY_TEST_SHADER_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}/shaders"
  SANDRAY_BASE_SHADER_DIR="$<TARGET_FILE_DIR:base>"
  SANDRAY_BASE_SHADER_SOURCE="${CMAKE_SOURCE_DIR}/base_shaders")
add_dependencies(sandray_tests base)
gtest_discover_tests(sandray_tests DISCOVERY_TIMEOUT 60)

# The image sampler reads no lattice value it did not write: its sources alone, under valgrind
# (which cannot run under the sanitizers, nor run OpenImageIO's dependencies).
find_program(VALGRIND valgrind)
if(VALGRIND AND NOT SANDRAY_SANITIZE AND NOT SANDRAY_FUZZ)
  add_executable(image_sampler_reads_check image_sampler_reads_check.cpp ${PROJECT_SOURCE_DIR}/kernel/render/image_sampler.cpp
                 ${PROJECT_SOURCE_DIR}/kernel/render/pixel_filter.cpp ${PROJECT_SOURCE_DIR}/kernel/render/sample_pattern.cpp
                 ${PROJECT_SOURCE_DIR}/kernel/render/progress_bar.cpp)
  target_include_directories(image_sampler_reads_check PRIVATE ${PROJECT_SOURCE_DIR}/kernel)
  target_link_libraries(image_sampler_reads_check PRIVATE TBB::tbb sandray::warnings)
  # A band's lattice reuses the last band's storage; this tells valgrind that its old values
  # count as unwritten, so that reading one is still caught (valgrind's headers come with it
  # on Debian; without them the check is weaker for bands, not broken).
  include(CheckIncludeFileCXX)
  check_include_file_cxx(valgrind/memcheck.h SANDRAY_HAVE_MEMCHECK_H)
  if(SANDRAY_HAVE_MEMCHECK_H)
    target_compile_definitions(image_sampler_reads_check PRIVATE SANDRAY_VALGRIND_CLIENT_REQUESTS)
  endif()
  add_test(NAME ImageSampler.ReadsNoValueItDidNotWrite
           COMMAND ${VALGRIND} -q --error-exitcode=9 $<TARGET_FILE:image_sampler_reads_check>)
  # The base shaders that trace, when their traces fail (trace depth 0): no colour a failed
  # trace left unwritten is read (mib_glossy_reflection read one, which came out NaN at times).
  add_test(NAME BaseShaders.ReadNothingAFailedTraceLeftUnwritten
           COMMAND ${VALGRIND} -q --error-exitcode=9 $<TARGET_FILE:sandray> -v 2 -threads 1
                   -L $<TARGET_FILE_DIR:base> -I ${PROJECT_SOURCE_DIR}/base_shaders
                   ${CMAKE_CURRENT_SOURCE_DIR}/valgrind/tracing_shaders_past_trace_depth.mi)
endif()

# Tests that need OpenImageIO (image output, the renderer) live in their own binary:
# OpenImageIO costs 0.3 s to load, which every discovered test process would pay.
add_executable(sandray_render_tests image_writer_test.cpp renderer_test.cpp unbuilt_features_test.cpp ray_visibility_test.cpp render_cases_test.cpp scene_arena_test.cpp
               base_shaders_test.cpp geometry_shaders_test.cpp)
target_link_libraries(sandray_render_tests PRIVATE sandray::renderer sandray::sandbox sandray::image OpenImageIO::OpenImageIO
                      sandray::warnings GTest::gtest_main)
sandray_exports_shader_api(sandray_render_tests)
add_dependencies(sandray_render_tests test_shaders base sandray-worker sandray_image_files sandray_oiio)
target_compile_definitions(sandray_render_tests PRIVATE
  SANDRAY_BASE_SHADER_DIR="$<TARGET_FILE_DIR:base>"
  SANDRAY_BASE_SHADER_SOURCE="${CMAKE_SOURCE_DIR}/base_shaders"
  SANDRAY_TEST_CASES="${CMAKE_CURRENT_SOURCE_DIR}/cases"
  SANDRAY_TEST_SHADER_DIR="$<TARGET_FILE_DIR:test_shaders>"
  SANDRAY_TEST_SHADER_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}/shaders")
gtest_discover_tests(sandray_render_tests DISCOVERY_TIMEOUT 60)

if(SANDRAY_FUZZ)
  add_executable(fuzz_parser fuzz/fuzz_parser.cpp)
  target_compile_options(fuzz_parser PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_parser PRIVATE -fsanitize=fuzzer)
  # The API objects without the export map: the fuzz target loads no libraries, and the
  # map would hide libFuzzer's and the sanitizers' own symbols.
  target_link_libraries(fuzz_parser PRIVATE sandray::session sandray::shader_api)
  # The ELF symbol reader: the host reads untrusted shader libraries with it.
  add_executable(fuzz_elf_exports fuzz/fuzz_elf_exports.cpp)
  target_compile_options(fuzz_elf_exports PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_elf_exports PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_elf_exports PRIVATE sandray::plugins)
  add_executable(fuzz_light_profile fuzz/fuzz_light_profile.cpp)
  target_compile_options(fuzz_light_profile PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_light_profile PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_light_profile PRIVATE sandray::plugins)
endif()

# The SDK headers compile as strict C99 and as C++; the installed package builds an
# out-of-tree shader library that sandray then loads.
add_test(NAME sdk_headers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sdk_headers_test.sh)
add_test(NAME sdk_package COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sdk_package_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(sdk_package PROPERTIES TIMEOUT 300)
add_test(NAME shader_api_exports COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/exports_test.sh $<TARGET_FILE:sandray>)
add_test(NAME sandray_shade COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/shade_test.sh $<TARGET_FILE:sandray-shade> $<TARGET_FILE_DIR:test_shaders>)
add_test(NAME base_shaders_on_the_grid COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/base_shade_test.sh $<TARGET_FILE:sandray-shade>
         $<TARGET_FILE_DIR:base> ${CMAKE_SOURCE_DIR}/base_shaders)
add_test(NAME examples_render COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/examples_test.sh $<TARGET_FILE:sandray>
         ${CMAKE_SOURCE_DIR}/examples $<TARGET_FILE_DIR:example_shaders> $<TARGET_FILE_DIR:base> ${CMAKE_SOURCE_DIR}/base_shaders)
set_tests_properties(examples_render PROPERTIES TIMEOUT 300)

# The sandbox: hostile shader libraries rendered by the sandray command line.
add_library(hostile_shaders MODULE sandbox/hostile_shaders.c)
set_target_properties(hostile_shaders PROPERTIES PREFIX "" C_STANDARD 99 C_VISIBILITY_PRESET hidden)
target_link_libraries(hostile_shaders PRIVATE sandray::sdk)
# Its crashes are the point: no sanitizer may turn them into something else.
target_compile_options(hostile_shaders PRIVATE -O1 -fno-sanitize=all -Wno-infinite-recursion)
target_link_options(hostile_shaders PRIVATE -fno-sanitize=all)
add_executable(sandray_sandbox_parts_tests sandbox_parts_test.cpp)
target_link_libraries(sandray_sandbox_parts_tests PRIVATE sandray::sandbox sandray::session sandray::warnings GTest::gtest_main)
sandray_exports_shader_api(sandray_sandbox_parts_tests)
add_dependencies(sandray_sandbox_parts_tests test_shaders hostile_shaders sandray-worker)
target_compile_definitions(sandray_sandbox_parts_tests PRIVATE SANDRAY_TEST_SHADER_DIR="$<TARGET_FILE_DIR:test_shaders>"
  SANDRAY_HOSTILE_LIBRARY="$<TARGET_FILE:hostile_shaders>")
gtest_discover_tests(sandray_sandbox_parts_tests DISCOVERY_TIMEOUT 60)

add_executable(sandray_sandbox_tests sandbox_test.cpp)
target_link_libraries(sandray_sandbox_tests PRIVATE OpenImageIO::OpenImageIO sandray::warnings GTest::gtest_main)
# The channel's layout (sandbox/worker_channel.h), which one hostile shader is told.
target_include_directories(sandray_sandbox_tests PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/kernel)
add_dependencies(sandray_sandbox_tests sandray sandray-worker hostile_shaders)
target_compile_definitions(sandray_sandbox_tests PRIVATE
  SANDRAY_EXECUTABLE="$<TARGET_FILE:sandray>"
  SANDRAY_HOSTILE_LIBRARY="$<TARGET_FILE:hostile_shaders>"
  SANDRAY_SANDBOX_CASES="${CMAKE_CURRENT_SOURCE_DIR}/sandbox")
gtest_discover_tests(sandray_sandbox_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Where methods fail (tests/stability_test.cpp), on the scenes of scripts/bench accuracy.
add_executable(sandray_stability_tests stability_test.cpp)
target_link_libraries(sandray_stability_tests PRIVATE sandray::accuracy_support sandray::warnings GTest::gtest_main)
add_dependencies(sandray_stability_tests sandray base accuracy_shaders)
target_compile_definitions(sandray_stability_tests PRIVATE
  SANDRAY_EXECUTABLE="$<TARGET_FILE:sandray>"
  SANDRAY_BASE_SHADER_DIR="$<TARGET_FILE_DIR:base>"
  SANDRAY_BASE_SHADER_SOURCE="${CMAKE_SOURCE_DIR}/base_shaders"
  SANDRAY_ACCURACY_SHADER_DIR="$<TARGET_FILE_DIR:accuracy_shaders>"
  SANDRAY_ACCURACY_SHADER_SOURCE="${CMAKE_SOURCE_DIR}/bench/accuracy")
gtest_discover_tests(sandray_stability_tests DISCOVERY_TIMEOUT 60)

# The measures of scripts/bench accuracy, on inputs worked out by hand.
add_executable(sandray_accuracy_measure_tests level_oracle_test.cpp image_measures_test.cpp)
target_link_libraries(sandray_accuracy_measure_tests PRIVATE sandray::accuracy_support sandray::warnings GTest::gtest_main)
gtest_discover_tests(sandray_accuracy_measure_tests DISCOVERY_TIMEOUT 60)
