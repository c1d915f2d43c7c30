# Benchmarks run by scripts/bench (not by the tests).
add_library(bench_shaders MODULE calls/bench_shaders.c)
set_target_properties(bench_shaders PROPERTIES PREFIX "" C_STANDARD 99 C_VISIBILITY_PRESET hidden)
target_link_libraries(bench_shaders PRIVATE sandray::sdk)

add_executable(bench_calls calls/bench_calls.cpp)
target_link_libraries(bench_calls PRIVATE sandray::session sandray::warnings)
sandray_exports_shader_api(bench_calls)

add_executable(bench_render render/bench_render.cpp)
target_include_directories(bench_render PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bench_render PRIVATE sandray::renderer embree sandray::warnings)
sandray_exports_shader_api(bench_render)

add_executable(bench_incremental incremental/bench_incremental.cpp)
target_include_directories(bench_incremental PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bench_incremental PRIVATE sandray::renderer sandray::warnings)
sandray_exports_shader_api(bench_incremental)

add_executable(bench_sandbox sandbox/bench_sandbox.cpp)
target_include_directories(bench_sandbox PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bench_sandbox PRIVATE sandray::sandbox sandray::session sandray::warnings)
sandray_exports_shader_api(bench_sandbox)

# scripts/bench accuracy (and the stability tests, which share its scenes and measures).
add_library(accuracy_shaders MODULE accuracy/accuracy_shaders.c)
set_target_properties(accuracy_shaders PROPERTIES PREFIX "" C_STANDARD 99 C_VISIBILITY_PRESET hidden)
target_link_libraries(accuracy_shaders PRIVATE sandray::sdk m)

add_library(accuracy_support STATIC accuracy/run_sandray.cpp accuracy/image_measures.cpp accuracy/generated_scenes.cpp
            accuracy/level_oracle.cpp)
target_include_directories(accuracy_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/accuracy)
target_link_libraries(accuracy_support PUBLIC OpenImageIO::OpenImageIO PRIVATE sandray::warnings)
add_library(sandray::accuracy_support ALIAS accuracy_support)

add_executable(bench_accuracy accuracy/bench_accuracy.cpp accuracy/bench_context.cpp accuracy/suite_sampling.cpp
               accuracy/suite_cost.cpp accuracy/suite_stability.cpp)
target_link_libraries(bench_accuracy PRIVATE sandray::accuracy_support sandray::warnings)
