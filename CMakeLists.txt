# GRANULAR-WET: builds the LAMMPS plugin build/granularwetplugin.so against the LAMMPS of the
# PyPI wheel installed in the project venv, plus the LAMMPS-free law unit tests (ctest).
cmake_minimum_required(VERSION 3.20)
project(granular_wet LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

set(GRANULAR_WET_VENV "${CMAKE_CURRENT_SOURCE_DIR}/.venv" CACHE PATH "Python venv holding the lammps and mpich wheels")
set(GRANULAR_WET_LAMMPS_DIR "" CACHE PATH "lammps package directory inside the venv (site-packages/lammps)")
if(NOT GRANULAR_WET_LAMMPS_DIR)
  file(GLOB _lammps_dirs "${GRANULAR_WET_VENV}/lib/python3*/site-packages/lammps")
  list(GET _lammps_dirs 0 GRANULAR_WET_LAMMPS_DIR)
endif()
if(NOT EXISTS "${GRANULAR_WET_LAMMPS_DIR}/cmake/LAMMPS/LAMMPSConfig.cmake")
  message(FATAL_ERROR "No LAMMPS wheel found at '${GRANULAR_WET_LAMMPS_DIR}': run 'make build' to create .venv")
endif()

# --- MPI: the mpich wheel of the venv, never a system MPI (a mismatch aborts at plugin load) --
set(MPI_CXX_COMPILER "${GRANULAR_WET_VENV}/bin/mpicxx" CACHE FILEPATH "" FORCE)
set(MPI_C_COMPILER "${GRANULAR_WET_VENV}/bin/mpicc" CACHE FILEPATH "" FORCE)

# --- LAMMPS: the wheel's package config computes its prefix one level too high and points at
# include/ instead of include/lammps. Write a corrected copy into the build tree. -------------
set(_src "${GRANULAR_WET_LAMMPS_DIR}/cmake/LAMMPS")
set(_dst "${CMAKE_BINARY_DIR}/lammps-config")
file(MAKE_DIRECTORY "${_dst}")
file(COPY "${_src}/LAMMPSConfig.cmake" "${_src}/LAMMPSConfigVersion.cmake"
     "${_src}/LAMMPS_Targets-release.cmake" DESTINATION "${_dst}")
file(READ "${_src}/LAMMPS_Targets.cmake" _targets)
string(REGEX REPLACE "get_filename_component\\(_IMPORT_PREFIX [^\n]*\n" "" _targets "${_targets}")
string(REPLACE "if(_IMPORT_PREFIX STREQUAL \"/\")"
               "set(_IMPORT_PREFIX \"${GRANULAR_WET_LAMMPS_DIR}\")\nif(_IMPORT_PREFIX STREQUAL \"/\")"
               _targets "${_targets}")
string(REPLACE "\${_IMPORT_PREFIX}/include\"" "\${_IMPORT_PREFIX}/include/lammps\"" _targets "${_targets}")
file(WRITE "${_dst}/LAMMPS_Targets.cmake" "${_targets}")

# EXACT also keeps a system liblammps-dev from being picked up.
find_package(LAMMPS 2025.7.22.4 EXACT CONFIG REQUIRED PATHS "${_dst}" NO_DEFAULT_PATH)
message(STATUS "GRANULAR-WET: LAMMPS ${LAMMPS_VERSION} from ${GRANULAR_WET_LAMMPS_DIR}")

# "2025.7.22" -> "22 Jul 2025", the string LAMMPS compares with lmp->version at plugin load
string(REGEX MATCH "^([0-9]+)\\.([0-9]+)\\.([0-9]+)" _v "${LAMMPS_VERSION}")
set(_months Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec)
math(EXPR _mi "${CMAKE_MATCH_2} - 1")
list(GET _months ${_mi} _month)
set(GRANULAR_WET_LAMMPS_VERSION "${CMAKE_MATCH_3} ${_month} ${CMAKE_MATCH_1}")

set(GRANULAR_WET_SOURCES
  src-granular-wet/plugin.cpp
  src-granular-wet/pair_granular_wet.cpp
  src-granular-wet/fix_granular_wet_state.cpp
  src-granular-wet/fix_granular_wet_state_resume.cpp
  src-granular-wet/fix_granular_wet_pbc.cpp
  src-granular-wet/fix_granular_wet_servo.cpp
  src-granular-wet/fix_granular_wet_shear.cpp
  src-granular-wet/fix_granular_wet_velocity.cpp
  src-granular-wet/fix_granular_wet_wall.cpp
  src-granular-wet/compute_granular_wet_stress.cpp
  src-granular-wet/compute_granular_wet_coordination.cpp
  src-granular-wet/compute_granular_wet_energy.cpp
  src-granular-wet/compute_granular_wet_equilibrium.cpp
  src-granular-wet/compute_granular_wet_clusters.cpp
  src-granular-wet/compute_granular_wet_lifetimes.cpp
  src-granular-wet/compute_granular_wet_ages.cpp
  src-granular-wet/compute_granular_wet_pairs.cpp)

add_library(granularwetplugin MODULE ${GRANULAR_WET_SOURCES})
target_include_directories(granularwetplugin PRIVATE src-granular-wet)
target_compile_definitions(granularwetplugin PRIVATE
  GRANULAR_WET_LAMMPS_VERSION="${GRANULAR_WET_LAMMPS_VERSION}")
# Headers, defines and MPI come from the imported target; the symbols themselves are resolved
# from the liblammps that loads the plugin, so the plugin does not link it.
target_include_directories(granularwetplugin PRIVATE
  $<TARGET_PROPERTY:LAMMPS::lammps,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_definitions(granularwetplugin PRIVATE
  $<TARGET_PROPERTY:LAMMPS::lammps,INTERFACE_COMPILE_DEFINITIONS>)
target_link_libraries(granularwetplugin PRIVATE MPI::MPI_CXX)
target_compile_options(granularwetplugin PRIVATE -Wall -Wextra -Wno-unused-parameter)
# The values are unchanged (sqrt of a negative is NaN either way); only errno is no longer set,
# which lets GCC inline sqrt as one instruction instead of guarding it with a libm call.
target_compile_options(granularwetplugin PRIVATE -fno-math-errno)
# The plugin is compiled where it runs, so by default it may use every instruction of this CPU
# (AVX2/AVX-512, FMA): bench/throughput.py measured the dry kernel ~20 % faster than with the
# generic x86-64 baseline of the LAMMPS wheel. Turn off for a plugin shared between machines.
option(GRANULAR_WET_NATIVE "compile the plugin and the law tests with -march=native" ON)
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-march=native GRANULAR_WET_HAVE_MARCH_NATIVE)
set(GRANULAR_WET_ARCH_FLAGS "")
if(GRANULAR_WET_NATIVE)
  if(NOT GRANULAR_WET_HAVE_MARCH_NATIVE)
    message(FATAL_ERROR "GRANULAR_WET_NATIVE=ON but the compiler rejects -march=native: configure with -DGRANULAR_WET_NATIVE=OFF")
  endif()
  set(GRANULAR_WET_ARCH_FLAGS -march=native)
endif()
target_compile_options(granularwetplugin PRIVATE ${GRANULAR_WET_ARCH_FLAGS})
set_target_properties(granularwetplugin PROPERTIES
  PREFIX "" SUFFIX ".so"
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}"
  INSTALL_RPATH "${GRANULAR_WET_VENV}/lib"
  BUILD_RPATH "${GRANULAR_WET_VENV}/lib")

# --- law unit tests: plain C++, include only src-granular-wet/law ---------------------------
enable_testing()
file(GLOB LAW_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tests/law/test_*.cpp")
foreach(t ${LAW_TESTS})
  get_filename_component(name "${t}" NAME_WE)
  add_executable(${name} "${t}")
  target_include_directories(${name} PRIVATE src-granular-wet tests/law)
  target_compile_options(${name} PRIVATE -Wall -Wextra -fno-math-errno ${GRANULAR_WET_ARCH_FLAGS})
  add_test(NAME law.${name} COMMAND ${name})
endforeach()

# --- the contact law's speed, block loop against the scalar loop (bench/contact_block_speed.cpp)
add_executable(bench_contact_block EXCLUDE_FROM_ALL bench/contact_block_speed.cpp)
target_include_directories(bench_contact_block PRIVATE src-granular-wet)
target_compile_options(bench_contact_block PRIVATE -fno-math-errno ${GRANULAR_WET_ARCH_FLAGS})

# --- in-tree compatibility: the style macros of a LAMMPS source build (compile only) --------
# The headers are compiled from a copy made by the rule of the real in-tree build
# (.ci/copy-styles, as .ci/cluster-check uses it), so that a file the copy misses fails here.
set(GRANULAR_WET_INTREE_SRC ${CMAKE_BINARY_DIR}/intree-src)
add_custom_target(intree_copy
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${GRANULAR_WET_INTREE_SRC}
  COMMAND ${CMAKE_SOURCE_DIR}/.ci/copy-styles ${GRANULAR_WET_INTREE_SRC}
  COMMENT "copying the styles as into a LAMMPS source tree")
add_library(intree_style_check OBJECT tests/intree/style_check.cpp)
add_dependencies(intree_style_check intree_copy)
target_include_directories(intree_style_check PRIVATE ${GRANULAR_WET_INTREE_SRC}
  $<TARGET_PROPERTY:LAMMPS::lammps,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_definitions(intree_style_check PRIVATE
  $<TARGET_PROPERTY:LAMMPS::lammps,INTERFACE_COMPILE_DEFINITIONS>)
target_link_libraries(intree_style_check PRIVATE MPI::MPI_CXX)
