cmake_minimum_required(VERSION 3.20)
# ITK's CMake config needs the C language enabled.
project(rvmedial VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(RVMEDIAL_BUILD_TESTS "Build the tests" ON)
option(RVMEDIAL_BUILD_BENCHMARKS "Build the benchmarks" ON)
# `make test-asan` and `make fuzz` (README, Development): AddressSanitizer and
# UndefinedBehaviorSanitizer on everything of ours, and the fuzz drivers in fuzz/.
option(RVMEDIAL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RVMEDIAL_FUZZ "Build the fuzz drivers (fuzz/; for AFL++, scripts/fuzz.sh)" OFF)
# The Python module (src/python/, README "Python"): pybind11 and numpy from Debian, built for
# Debian's own interpreter (/usr/bin/python3) unless Python_EXECUTABLE says otherwise.
option(RVMEDIAL_PYTHON "Build the Python module rvmedial" ON)
if(RVMEDIAL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_compile_definitions(RVMEDIAL_SANITIZED=1)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CGAL 5.5 REQUIRED)
find_package(TBB REQUIRED)
find_package(ZLIB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
# ITKIOGDCM (DICOM) is not among the components: it goes into a module loaded on demand
# (src/io/dicom_module.cpp), so that GDCM's start-up is paid only for DICOM files.
find_package(ITK 5.2 REQUIRED COMPONENTS
  ITKCommon ITKIOImageBase ITKIONIFTI ITKIONRRD ITKIOMeta ITKConnectedComponents)
include(${ITK_USE_FILE})
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel FiltersCore FiltersGeneral FiltersGeometry
  FiltersModeling ImagingStencil IOLegacy IOXML IOGeometry)

if(RVMEDIAL_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 CONFIG REQUIRED)
endif()

set(RVMEDIAL_EXAMPLE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/examples/biv-me-patient1")

add_subdirectory(src)
if(RVMEDIAL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RVMEDIAL_FUZZ)
  add_subdirectory(fuzz)
endif()
if(RVMEDIAL_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
