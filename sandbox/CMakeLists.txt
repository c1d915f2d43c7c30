# The sandbox: untrusted shader libraries shade in locked-down worker processes.
pkg_check_modules(SECCOMP REQUIRED IMPORTED_TARGET libseccomp)

add_library(sandray_sandbox STATIC
  band_values.cpp
  outcome.cpp
  futex_word.cpp
  lockdown.cpp
  scene_snapshot.cpp
  worker_process.cpp
  worker_pool.cpp
)
add_library(sandray::sandbox ALIAS sandray_sandbox)
target_include_directories(sandray_sandbox PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sandray_sandbox PUBLIC sandray::renderer PkgConfig::SECCOMP PRIVATE sandray::warnings)
include(GNUInstallDirs)
target_compile_definitions(sandray_sandbox PRIVATE
  SANDRAY_WORKER_BUILD_PATH="$<TARGET_FILE:sandray-worker>"
  SANDRAY_WORKER_INSTALLED_PATH="${CMAKE_INSTALL_FULL_BINDIR}/sandray-worker")

add_executable(sandray-worker worker_main.cpp refused_opens.cpp)
target_link_libraries(sandray-worker PRIVATE sandray::sandbox sandray::session sandray::renderer sandray::warnings
                      sandray::shader_api ${CMAKE_DL_LIBS})
# Like every shader host it exports the mi_* API, and also its file-opening functions
# (refused_opens.h), which shader libraries then call.
target_link_options(sandray-worker PRIVATE "LINKER:--export-dynamic"
  "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/worker_exports.map")
install(TARGETS sandray-worker RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
