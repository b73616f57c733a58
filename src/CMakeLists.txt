# One static library holds every stage; the CLI links it, and so do the tests.
add_library(rvmedial_lib STATIC
  core/cgal_bridge.cpp
  core/mesh_measures.cpp
  core/mesh_vertices.cpp
  core/spatial_order.cpp
  io/atomic_file.cpp
  io/image_io.cpp
  io/header_checks.cpp
  io/mesh_io.cpp
  io/modules.cpp
  io/mesh_checks.cpp
  io/inputs.cpp
  io/json_io.cpp
  io/markups.cpp
  io/outputs.cpp
  io/phases.cpp
  io/report.cpp
  io/series.cpp
  io/vtp_edit.cpp
  surface/labels.cpp
  surface/distance.cpp
  surface/edt.cpp
  surface/relax.cpp
  surface/gaussian_resample.cpp
  surface/contour.cpp
  surface/remesh.cpp
  surface/mesh_repair.cpp
  surface/voxelize.cpp
  surface/inside.cpp
  surface/surface.cpp
  voronoi/delaunay.cpp
  voronoi/cell_labels.cpp
  voronoi/voronoi.cpp
  voronoi/umbrellas.cpp
  medial/complex_edges.cpp
  medial/collapse.cpp
  medial/medial.cpp
  medial/reconstruction.cpp
  scaffold/prune.cpp
  scaffold/curves.cpp
  scaffold/scaffold.cpp
  scaffold/significance.cpp
  curvature/curvature.cpp
  partition/partition.cpp
  partition/pieces.cpp
  partition/disks.cpp
  partition/labels.cpp
  partition/search.cpp
  partition/recursive.cpp
  surfacemap/surfacemap.cpp
  sequence/sequence.cpp
  sequence/nearest_grid.cpp
  sequence/nearest_walk.cpp
  sequence/cycle_partition.cpp
  regions/volumes.cpp
  regions/function.cpp
  regions/anatomy.cpp
  phantom/phantom.cpp
  phantom/twisted_slab.cpp
  pipeline/phase.cpp
  pipeline/regions.cpp
  pipeline/series.cpp
  pipeline/series_regions.cpp
  pipeline/cycle.cpp
  pipeline/cycle_flow.cpp
  pipeline/run.cpp
  pipeline/options.cpp
  report/report.cpp
  report/viewer_mesh.cpp
  report/clustering.cpp
  report/figures.cpp
  report/bundle.cpp
  cohort/cohort.cpp
  cohort/gather.cpp
  cohort/bundle.cpp
)
target_include_directories(rvmedial_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Position-independent, so that the Python module (a shared object) links it as well.
set_target_properties(rvmedial_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_definitions(rvmedial_lib PUBLIC RVMEDIAL_VERSION="${PROJECT_VERSION}")
# VTK's IOGeometry (the STL and OBJ readers) goes into a module loaded on demand, below.
set(RVMEDIAL_VTK_LIBRARIES ${VTK_LIBRARIES})
list(REMOVE_ITEM RVMEDIAL_VTK_LIBRARIES VTK::IOGeometry)
target_link_libraries(rvmedial_lib
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json CLI11::CLI11
  PUBLIC TBB::tbb
  PRIVATE CGAL::CGAL ZLIB::ZLIB ${ITK_LIBRARIES} ${RVMEDIAL_VTK_LIBRARIES})
vtk_module_autoinit(TARGETS rvmedial_lib MODULES ${RVMEDIAL_VTK_LIBRARIES})

# The pages' scripts: web/src bundled by esbuild (installed with the other web packages by
# scripts/install-deps.sh, npm ci against web/package-lock.json), each embedded by a
# bundle.cpp: report.js (report/bundle.cpp) and cohort.js (cohort/bundle.cpp).
set(RVMEDIAL_WEB ${PROJECT_SOURCE_DIR}/web)
set(RVMEDIAL_ESBUILD ${RVMEDIAL_WEB}/node_modules/.bin/esbuild)
if(NOT EXISTS ${RVMEDIAL_ESBUILD})
  message(FATAL_ERROR "web/node_modules is missing: run `make` (scripts/install-deps.sh "
                      "installs the web packages with npm ci)")
endif()
file(GLOB RVMEDIAL_WEB_SOURCES CONFIGURE_DEPENDS ${RVMEDIAL_WEB}/src/*.js)
# web/src/NAME.js -> build/web/NAME.js, embedded by SOURCE, which sees its path as DEFINE.
function(rvmedial_page_script name source define)
  set(bundle ${CMAKE_BINARY_DIR}/web/${name}.js)
  add_custom_command(OUTPUT ${bundle}
    COMMAND ${RVMEDIAL_ESBUILD} src/${name}.js --bundle --minify --format=iife --target=es2020
            --log-level=warning --outfile=${bundle}
    DEPENDS ${RVMEDIAL_WEB_SOURCES} ${RVMEDIAL_WEB}/package-lock.json
    WORKING_DIRECTORY ${RVMEDIAL_WEB}
    COMMENT "Bundling the ${name} page's script (esbuild)")
  add_custom_target(rvmedial_${name}_script DEPENDS ${bundle})
  add_dependencies(rvmedial_lib rvmedial_${name}_script)
  set_source_files_properties(${source} PROPERTIES OBJECT_DEPENDS ${bundle}
                              COMPILE_DEFINITIONS ${define}="${bundle}")
endfunction()
rvmedial_page_script(report report/bundle.cpp RVMEDIAL_REPORT_SCRIPT)
rvmedial_page_script(cohort cohort/bundle.cpp RVMEDIAL_COHORT_SCRIPT)

# ITK's DICOM IO as a module beside the executable (io/image_io.cpp loads it on demand).
add_library(rvmedial_dicom MODULE io/dicom_module.cpp)
target_link_libraries(rvmedial_dicom PRIVATE ITKIOGDCM gdcmCommon)
target_include_directories(rvmedial_dicom PRIVATE ${ITKGDCM_INCLUDE_DIRS})
set_target_properties(rvmedial_dicom PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
  COMPILE_DEFINITIONS "")  # no ITK factory registration manager of its own
target_compile_definitions(rvmedial_lib PRIVATE
  RVMEDIAL_DICOM_MODULE="$<TARGET_FILE:rvmedial_dicom>")
add_dependencies(rvmedial_lib rvmedial_dicom)
# VTK's STL and OBJ readers as a module beside the executable (io/mesh_io.cpp loads it on
# demand): IOGeometry brings 20 libraries, 10 ms of every start of the program.
add_library(rvmedial_meshio MODULE io/mesh_module.cpp)
target_link_libraries(rvmedial_meshio PRIVATE VTK::IOGeometry)
vtk_module_autoinit(TARGETS rvmedial_meshio MODULES VTK::IOGeometry)
set_target_properties(rvmedial_meshio PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_definitions(rvmedial_lib PRIVATE
  RVMEDIAL_MESHIO_MODULE="$<TARGET_FILE:rvmedial_meshio>")
add_dependencies(rvmedial_lib rvmedial_meshio)
target_link_libraries(rvmedial_lib PRIVATE ${CMAKE_DL_LIBS})

add_executable(rvmedial
  cli/main.cpp
  cli/cmd_info.cpp
  cli/cmd_surface.cpp
  cli/cmd_phantom.cpp
  cli/cmd_run.cpp
  cli/cmd_report.cpp
  cli/cmd_cohort.cpp
  cli/progress.cpp
  cli/messages.cpp
)
target_link_libraries(rvmedial PRIVATE rvmedial_lib CLI11::CLI11)
set_target_properties(rvmedial PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# `rvmedial cohort` finds workflow/Snakefile of this source tree when not told otherwise.
set_source_files_properties(cli/cmd_cohort.cpp PROPERTIES COMPILE_DEFINITIONS
                            RVMEDIAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# CGAL's parallel spatial sort (before the Delaunay insertion) needs its TBB switch; only
# this file uses it, so the rest of CGAL stays as it is.
set_source_files_properties(voronoi/delaunay.cpp PROPERTIES COMPILE_DEFINITIONS
                            CGAL_LINKED_WITH_TBB)

# ITK 5.2's neighborhood iterator (instantiated by the connected components in labels.cpp)
# offsets a null pointer (itkConstNeighborhoodIterator.hxx:705), which UBSan's pointer-overflow
# check stops at; that check alone is off in the files that instantiate ITK's templates.
if(RVMEDIAL_SANITIZE)
  set_source_files_properties(surface/labels.cpp io/image_io.cpp io/dicom_module.cpp
                              PROPERTIES COMPILE_OPTIONS -fno-sanitize=pointer-overflow)
endif()

# The Python package: build/python/rvmedial/ holds src/python/rvmedial/*.py, *.pyi and the
# extension _core (module.cpp, convert.cpp, progress.cpp); PYTHONPATH=build/python imports it.
if(RVMEDIAL_PYTHON)
  set(RVMEDIAL_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/rvmedial)
  pybind11_add_module(rvmedial_python MODULE python/module.cpp python/convert.cpp
                      python/progress.cpp)
  target_link_libraries(rvmedial_python PRIVATE rvmedial_lib CLI11::CLI11)
  set_target_properties(rvmedial_python PROPERTIES OUTPUT_NAME _core
                        LIBRARY_OUTPUT_DIRECTORY ${RVMEDIAL_PYTHON_DIR})
  file(GLOB RVMEDIAL_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/rvmedial/*)
  foreach(f ${RVMEDIAL_PYTHON_FILES})
    get_filename_component(name ${f} NAME)
    configure_file(${f} ${RVMEDIAL_PYTHON_DIR}/${name} COPYONLY)
  endforeach()
endif()
