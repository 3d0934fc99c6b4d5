find_package(GTest REQUIRED)
include(GoogleTest)

# Every tests/<group>/test_*.cpp is its own executable, so a slow or crashing test stays apart.
function(dg_add_tests group)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${group}/test_*.cpp)
  foreach(src ${srcs})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${group}_${name} ${src})
    target_link_libraries(${group}_${name} PRIVATE ${ARGN} GTest::gtest_main)
    target_include_directories(${group}_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(${group}_${name} PRIVATE
      DUALGRASP_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      DUALGRASP_CORPUS_DIR="${CMAKE_SOURCE_DIR}/../shared/corpus"
      DUALGRASP_BINARY="${CMAKE_BINARY_DIR}/bin/dualgrasp"
      DUALGRASP_BUILD_DIR="${CMAKE_BINARY_DIR}")
    gtest_discover_tests(${group}_${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${group})
  endforeach()
endfunction()

dg_add_tests(core dualgrasp_core)
if(NOT DUALGRASP_CORE_ONLY)
  find_package(fcl QUIET)
  pkg_check_modules(FCL REQUIRED IMPORTED_TARGET fcl)
  dg_add_tests(app dualgrasp_app PkgConfig::WEBPDEMUX)
  dg_add_tests(viewer dualgrasp_viewer)
  dg_add_tests(render dualgrasp_render)
  dg_add_tests(oracle dualgrasp_core PkgConfig::FCL)
endif()
