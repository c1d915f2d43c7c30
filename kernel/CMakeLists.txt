# The kernel: lexer, parser, scene database, commands. No renderer dependencies.
add_library(sandray_kernel STATIC
  base/did_you_mean.cpp
  base/files.cpp
  base/messages.cpp
  base/source_location.cpp
  base/stack_depth.cpp
  mi/token.cpp
  mi/lexer.cpp
  mi/environment.cpp
  mi/preprocessor.cpp
  mi/scene_ast.cpp
  mi/statement_tables.cpp
  mi/parser.cpp
  mi/parse_values.cpp
  mi/parse_elements.cpp
  mi/parse_object.cpp
  mi/parse_declare.cpp
  mi/echo_writer.cpp
  db/database.cpp
  db/references.cpp
)
add_library(sandray::kernel ALIAS sandray_kernel)
target_include_directories(sandray_kernel PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sandray_kernel PRIVATE sandray::warnings)

# Render building blocks without heavy dependencies: camera model, pixel filters, sample positions,
# the adaptive image sampler (TBB threads).
add_library(sandray_render_core STATIC
  render/camera_model.cpp
  render/image_sampler.cpp
  render/pixel_filter.cpp
  render/progress_bar.cpp
  render/sample_pattern.cpp
  render/triangulate.cpp
)
add_library(sandray::render_core ALIAS sandray_render_core)
target_include_directories(sandray_render_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sandray_render_core PUBLIC TBB::tbb PRIVATE sandray::warnings)

# Image output and textures: the kernel's side encodes images and loads the image file module
# (OpenEXR, PNG) and the OpenImageIO module on first use (render/image_files_module.h,
# render/oiio_module.h). Each module alone links its libraries: OpenImageIO costs a process 0.33 s
# to load, OpenEXR and libpng about 4 ms.
add_library(sandray_image STATIC render/image_writer.cpp render/image_encoding.cpp render/image_formats.cpp
            render/texture_cache.cpp render/loadable_module.cpp render/oiio_module.cpp render/image_files_module.cpp)
add_library(sandray::image ALIAS sandray_image)
target_link_libraries(sandray_image PUBLIC sandray::render_core sandray::kernel ${CMAKE_DL_LIBS} PRIVATE sandray::warnings)
add_library(sandray_oiio MODULE render/oiio/oiio_image_writer.cpp render/oiio/oiio_textures.cpp)
set_target_properties(sandray_oiio PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden)
target_include_directories(sandray_oiio PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sandray_oiio PRIVATE OpenImageIO::OpenImageIO sandray::warnings)
add_library(sandray_image_files MODULE render/image_files/exr_writer.cpp render/image_files/half_conversion.cpp
            render/image_files/png_writer.cpp)
set_target_properties(sandray_image_files PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden)
target_include_directories(sandray_image_files PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sandray_image_files PRIVATE OpenEXR::OpenEXR PNG::PNG sandray::warnings)
include(GNUInstallDirs)
target_compile_definitions(sandray_image PRIVATE
  SANDRAY_OIIO_MODULE_BUILD_PATH="$<TARGET_FILE:sandray_oiio>"
  SANDRAY_OIIO_MODULE_INSTALLED_PATH="${CMAKE_INSTALL_FULL_LIBDIR}/sandray/sandray_oiio.so"
  SANDRAY_IMAGE_FILES_MODULE_BUILD_PATH="$<TARGET_FILE:sandray_image_files>"
  SANDRAY_IMAGE_FILES_MODULE_INSTALLED_PATH="${CMAKE_INSTALL_FULL_LIBDIR}/sandray/sandray_image_files.so")
install(TARGETS sandray_oiio sandray_image_files LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/sandray)

# The renderer: scene compilation to Embree, eye rays, shading through the plugin host, output.
add_library(sandray_renderer STATIC render/render_scene.cpp render/scene_arena.cpp render/stale_segments.cpp render/renderer.cpp render/renderer_lights.cpp render/renderer_outputs.cpp render/frame_buffers.cpp render/unbuilt_features.cpp render/ray_visibility.cpp
            render/renderer_rays.cpp render/renderer_textures.cpp)
add_library(sandray::renderer ALIAS sandray_renderer)
target_link_libraries(sandray_renderer PUBLIC sandray::session sandray::image sandray::render_core embree TBB::tbb
                      PRIVATE sandray::warnings)

# Commands and sessions: the kernel plus the plugin host.
add_library(sandray_session STATIC
  cmd/version.cpp
  cmd/scene_builder.cpp
  cmd/geometry_shaders.cpp
  cmd/debug_dump.cpp
  cmd/session.cpp
)
add_library(sandray::session ALIAS sandray_session)
target_link_libraries(sandray_session PUBLIC sandray::kernel sandray::plugins PRIVATE sandray::warnings)
include(GNUInstallDirs)
target_compile_definitions(sandray_session PRIVATE
  SANDRAY_INSTALLED_LIBDIR="${CMAKE_INSTALL_FULL_LIBDIR}/sandray"
  SANDRAY_BUILD_BASE_DIR="${PROJECT_BINARY_DIR}/base_shaders")

add_library(sandray_cli STATIC cli/command_line.cpp)
add_library(sandray::cli ALIAS sandray_cli)
target_include_directories(sandray_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sandray_cli PUBLIC Boost::program_options PRIVATE sandray::warnings)

add_executable(sandray cli/main.cpp)
add_dependencies(sandray sandray_oiio sandray_image_files)
target_link_libraries(sandray PRIVATE sandray::session sandray::renderer sandray::sandbox sandray::cli sandray::warnings)
sandray_exports_shader_api(sandray)
include(GNUInstallDirs)
install(TARGETS sandray RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
