find_package(benchmark REQUIRED)
add_executable(bench_surface bench_surface.cpp)
target_link_libraries(bench_surface PRIVATE rvmedial_lib benchmark::benchmark)
target_compile_definitions(bench_surface PRIVATE RVMEDIAL_EXAMPLE_DIR="${RVMEDIAL_EXAMPLE_DIR}")
