cmake_minimum_required(VERSION 3.25)
project(DualGrasp VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# DUALGRASP_CORE_ONLY builds core/ and its tests alone (the sanitizer job in .ci/run).
option(DUALGRASP_CORE_ONLY "Build only core/ and its tests" OFF)
option(DUALGRASP_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(DUALGRASP_TESTS "Build the tests" ON)
option(DUALGRASP_BENCH "Build the benchmarks" ON)
# DUALGRASP_FUZZ builds the libFuzzer targets in fuzz/ (clang; use with DUALGRASP_CORE_ONLY).
option(DUALGRASP_FUZZ "Build the libFuzzer targets (clang, ASan + UBSan)" OFF)

if(DUALGRASP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(DUALGRASP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DUALGRASP_FUZZ needs clang (e.g. CXX=clang++-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(assimp REQUIRED)
find_package(Qhull REQUIRED)
find_package(Boost REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(nlohmann_json REQUIRED)

# Each layer sees only the layers below it: its include directory holds just its own folder
# (a link to it), so `#include "viewer/..."` from render/ or `#include "render/..."` from core/
# is a build error. core: core; render: core, render; viewer: + viewer; app: all.
function(dg_layer_includes target layer)
  set(dir ${CMAKE_BINARY_DIR}/include/${layer})
  file(MAKE_DIRECTORY ${dir})
  if(NOT EXISTS ${dir}/${layer})
    file(CREATE_LINK ${CMAKE_SOURCE_DIR}/${layer} ${dir}/${layer} SYMBOLIC)
  endif()
  target_include_directories(${target} PUBLIC ${dir})
endfunction()

# ---- core: plain geometry (Eigen, qhull, Boost.Geometry, assimp for import) ----
file(GLOB CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/core/*.cpp)
add_library(dualgrasp_core STATIC ${CORE_SOURCES})
dg_layer_includes(dualgrasp_core core)
target_link_libraries(dualgrasp_core PUBLIC Eigen3::Eigen Boost::boost Threads::Threads
                      PRIVATE assimp::assimp Qhull::qhull_r nlohmann_json::nlohmann_json)
target_compile_definitions(dualgrasp_core PUBLIC DUALGRASP_VERSION="${PROJECT_VERSION}")

if(NOT DUALGRASP_CORE_ONLY)
  find_package(CLI11 REQUIRED)
  find_package(glfw3 REQUIRED)
  pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
  pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
  pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
  # Animated WebP (render/animation.h): the encoder in libwebpmux, the decoder (tests) in libwebpdemux.
  pkg_check_modules(WEBPMUX REQUIRED IMPORTED_TARGET libwebpmux)
  pkg_check_modules(WEBPDEMUX REQUIRED IMPORTED_TARGET libwebpdemux)

  # ---- shaders/ embedded into the binary: shaders/*.glsl -> generated C++ table ----
  file(GLOB SHADER_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/shaders/*.glsl)
  set(SHADER_CPP ${CMAKE_BINARY_DIR}/generated/embedded_shaders.cpp)
  add_custom_command(OUTPUT ${SHADER_CPP}
    COMMAND ${CMAKE_COMMAND} -DOUT=${SHADER_CPP} -DSHADER_DIR=${CMAKE_SOURCE_DIR}/shaders
            -P ${CMAKE_SOURCE_DIR}/cmake/embed_shaders.cmake
    DEPENDS ${SHADER_FILES} ${CMAKE_SOURCE_DIR}/cmake/embed_shaders.cmake
    COMMENT "Embedding shaders")

  # ---- render: OpenGL 3.3 core renderer, EGL and GLFW contexts (no ImGui) ----
  file(GLOB RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/render/*.cpp)
  add_library(dualgrasp_render STATIC ${RENDER_SOURCES} ${SHADER_CPP})
  target_link_libraries(dualgrasp_render PUBLIC dualgrasp_core PkgConfig::EPOXY PkgConfig::EGL
                        glfw PkgConfig::STB PRIVATE PkgConfig::WEBPMUX)
  dg_layer_includes(dualgrasp_render render)

  # ---- viewer: the interactive viewer (the only layer with ImGui and GLFW input) ----
  file(GLOB VIEWER_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/viewer/*.cpp)
  add_library(dualgrasp_viewer STATIC ${VIEWER_SOURCES})
  # ImGui (static, backends compiled in) must come before glfw on the link line.
  target_link_libraries(dualgrasp_viewer PUBLIC PkgConfig::IMGUI dualgrasp_render dualgrasp_core glfw)
  dg_layer_includes(dualgrasp_viewer viewer)

  # ---- app: the dualgrasp executable ----
  file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/app/*.cpp)
  list(FILTER APP_SOURCES EXCLUDE REGEX ".*/main\\.cpp$")
  add_library(dualgrasp_app STATIC ${APP_SOURCES})
  target_link_libraries(dualgrasp_app PUBLIC dualgrasp_viewer dualgrasp_render dualgrasp_core
                        nlohmann_json::nlohmann_json CLI11::CLI11)
  dg_layer_includes(dualgrasp_app app)
  add_executable(dualgrasp ${CMAKE_SOURCE_DIR}/app/main.cpp)
  target_link_libraries(dualgrasp PRIVATE dualgrasp_app)
endif()

if(DUALGRASP_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DUALGRASP_FUZZ)
  add_subdirectory(fuzz)
endif()
if(DUALGRASP_BENCH AND NOT DUALGRASP_CORE_ONLY)
  add_subdirectory(bench)
endif()
