# Fuzz drivers for the input readers (scripts/fuzz.sh runs them under AFL++). Each reads the
# file named on its command line as a user's file would be read: the only acceptable outcomes
# are a result or an rvmedial::Error; anything else (a signal, another exception) is a crash.
foreach(target fuzz_mesh fuzz_image)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE rvmedial_lib)
endforeach()
add_executable(fuzz_seeds fuzz_seeds.cpp)
target_link_libraries(fuzz_seeds PRIVATE rvmedial_lib)
target_include_directories(fuzz_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR})
target_include_directories(fuzz_mesh PRIVATE ${PROJECT_SOURCE_DIR})
target_include_directories(fuzz_image PRIVATE ${PROJECT_SOURCE_DIR})
