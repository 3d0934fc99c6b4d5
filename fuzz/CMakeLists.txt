# libFuzzer targets (clang only), built with -DDUALGRASP_FUZZ=ON -DDUALGRASP_CORE_ONLY=ON:
# everything compiled with ASan + UBSan and libFuzzer's coverage; see README, "Fuzzing".
find_package(CLI11 REQUIRED)
function(dg_add_fuzzer name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE dualgrasp_core nlohmann_json::nlohmann_json CLI11::CLI11)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  # The harnesses compile app/ and viewer/ sources beside core (no render, no ImGui).
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
endfunction()
dg_add_fuzzer(fuzz_mesh fuzz_mesh.cpp ${CMAKE_SOURCE_DIR}/app/model_json.cpp)
dg_add_fuzzer(fuzz_gripper fuzz_gripper.cpp ${CMAKE_SOURCE_DIR}/app/gripper_io.cpp)
dg_add_fuzzer(fuzz_script fuzz_script.cpp ${CMAKE_SOURCE_DIR}/viewer/script.cpp)
