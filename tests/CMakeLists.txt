find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests: fast, one executable per stage folder.
function(rvmedial_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE rvmedial_lib GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    RVMEDIAL_EXAMPLE_DIR="${RVMEDIAL_EXAMPLE_DIR}"
    RVMEDIAL_CLI="$<TARGET_FILE:rvmedial>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()

rvmedial_test(test_io io/test_inputs.cpp io/test_image_io.cpp io/itk_fixtures.cpp io/test_mesh_io.cpp io/test_atomic.cpp
              io/test_fuzz_corpus.cpp io/test_markups.cpp)
target_include_directories(test_io PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_io PRIVATE RVMEDIAL_FUZZ_DIR="${PROJECT_SOURCE_DIR}/fuzz")
rvmedial_test(test_surface surface/test_surface_phantoms.cpp surface/test_mesh_input.cpp surface/test_labels.cpp
              surface/test_inside.cpp surface/test_gaussian_resample.cpp surface/test_relax.cpp
              surface/test_distance.cpp surface/test_edt.cpp)
rvmedial_test(test_core core/test_mesh_measures.cpp core/test_mesh_vertices.cpp core/test_cgal_bridge.cpp
              core/test_spatial_order.cpp)
rvmedial_test(test_phantom phantom/test_phantom.cpp)
rvmedial_test(test_cli cli/test_cli.cpp cli/test_bad_inputs.cpp cli/test_run_series.cpp
              cli/test_faithful_files.cpp cli/test_hostile_inputs.cpp
              cli/test_full_disk.cpp
              io/itk_fixtures.cpp)
add_dependencies(test_cli rvmedial)
target_link_libraries(test_cli PRIVATE ZLIB::ZLIB)
rvmedial_test(test_voronoi voronoi/test_voronoi.cpp)
rvmedial_test(test_medial medial/test_medial_analytic.cpp medial/test_medial_properties.cpp
              medial/test_complex_edges.cpp medial/test_reconstruction.cpp)
rvmedial_test(test_scaffold scaffold/test_scaffold_shapes.cpp scaffold/test_scaffold_units.cpp)
rvmedial_test(test_curvature curvature/test_curvature.cpp)
rvmedial_test(test_partition partition/test_partition.cpp)
rvmedial_test(test_surfacemap surfacemap/test_surfacemap.cpp)
rvmedial_test(test_regions regions/test_volumes.cpp regions/test_function.cpp regions/test_anatomy.cpp)
rvmedial_test(test_sequence sequence/test_track.cpp sequence/test_nearest_grid.cpp
              sequence/test_nearest_walk.cpp)
rvmedial_test(test_report report/test_report.cpp report/test_clustering.cpp)
rvmedial_test(test_pipeline pipeline/test_run.cpp pipeline/test_ready_queue.cpp)
add_dependencies(test_report rvmedial)
target_link_libraries(test_report PRIVATE ZLIB::ZLIB ${VTK_LIBRARIES})

# End-to-end: every phase of the example heart (slow, label "e2e"; `make test` runs them).
add_executable(test_e2e_heart e2e/test_heart_surface.cpp e2e/test_heart_medial.cpp
  e2e/test_heart_series.cpp e2e/test_heart_stability.cpp e2e/test_heart_regions.cpp
  sequence/test_cycles.cpp
  sequence/test_cycle_partition.cpp
  report/test_report_page.cpp)
target_link_libraries(test_e2e_heart PRIVATE rvmedial_lib GTest::gtest GTest::gtest_main ZLIB::ZLIB)
target_include_directories(test_e2e_heart PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_e2e_heart PRIVATE RVMEDIAL_EXAMPLE_DIR="${RVMEDIAL_EXAMPLE_DIR}"
  RVMEDIAL_CLI="$<TARGET_FILE:rvmedial>" RVMEDIAL_HEART_RUNS_DIR="${CMAKE_CURRENT_BINARY_DIR}/heart-runs")
add_dependencies(test_e2e_heart rvmedial)
# Under the sanitizers the 25-phase run takes 29 minutes beside another test (measured): more
# time there, so that a slow run is not reported as a failure.
if(RVMEDIAL_SANITIZE)
  set(RVMEDIAL_E2E_TIMEOUT 5400)
else()
  set(RVMEDIAL_E2E_TIMEOUT 1800)
endif()
gtest_discover_tests(test_e2e_heart DISCOVERY_TIMEOUT 60 PROPERTIES LABELS e2e
                     TIMEOUT ${RVMEDIAL_E2E_TIMEOUT})
target_link_libraries(test_voronoi PRIVATE CGAL::CGAL)
if(RVMEDIAL_SANITIZE)  # as in src/CMakeLists.txt: ITK's templates offset a null pointer
  set_source_files_properties(io/itk_fixtures.cpp PROPERTIES COMPILE_OPTIONS
                              -fno-sanitize=pointer-overflow)
endif()

# The Python module (src/python/) through pytest, with Debian's interpreter: the unit tests
# on phantoms, and the example heart's phases (label e2e).
if(RVMEDIAL_PYTHON)
  set(RVMEDIAL_PYTEST_ENV
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python"
    "RVMEDIAL_CLI=$<TARGET_FILE:rvmedial>"
    "RVMEDIAL_EXAMPLE_DIR=${RVMEDIAL_EXAMPLE_DIR}"
    "RVMEDIAL_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "RVMEDIAL_BUILD_DIR=${CMAKE_BINARY_DIR}")
  # faulthandler_timeout: a test that hangs prints every thread's stack before CTest kills it.
  foreach(suite module heart install)
    add_test(NAME python.${suite}
      COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider -o faulthandler_timeout=300
              ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${suite}.py)
    set_tests_properties(python.${suite} PROPERTIES ENVIRONMENT "${RVMEDIAL_PYTEST_ENV}"
                         TIMEOUT 900)
  endforeach()
  set_tests_properties(python.heart python.install PROPERTIES LABELS e2e)
  # pip builds in the same folder: not beside another test that could be building there.
  set_tests_properties(python.install PROPERTIES RUN_SERIAL TRUE)
endif()

# The cohort workflow (workflow/Snakefile) with Snakemake on a synthetic cohort (label e2e),
# and the cohort file's parser and tables (unit).
rvmedial_test(test_cohort cohort/test_cohort.cpp)
# Without Snakemake the test still runs, and fails saying so (`make` installs it).
find_program(RVMEDIAL_SNAKEMAKE snakemake)
if(NOT RVMEDIAL_SNAKEMAKE)
  message(WARNING "snakemake is missing (scripts/install-deps.sh installs it): the test "
                  "cohort.workflow will fail")
endif()
set(RVMEDIAL_PYTEST ${Python_EXECUTABLE})
if(NOT RVMEDIAL_PYTEST)
  set(RVMEDIAL_PYTEST /usr/bin/python3)
endif()
add_test(NAME cohort.workflow
  COMMAND ${RVMEDIAL_PYTEST} -m pytest -q -p no:cacheprovider
          ${CMAKE_CURRENT_SOURCE_DIR}/cohort/test_workflow.py)
set_tests_properties(cohort.workflow PROPERTIES LABELS e2e TIMEOUT 900 ENVIRONMENT
  "RVMEDIAL_CLI=$<TARGET_FILE:rvmedial>;RVMEDIAL_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
