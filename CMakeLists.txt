cmake_minimum_required(VERSION 3.20)
project(lemca VERSION 0.1.0 LANGUAGES C CXX)

# options and defaults: c++20, release, compile_commands for tools.
option(LEMCA_BUILD_TESTS "build the catch2 tests" ON)
option(LEMCA_WERROR "treat warnings as errors" OFF)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(LEMCA_WERROR)
  add_compile_options(-Werror)
endif()

# debian bookworm packages (scripts/install-deps.sh).
find_package(mujoco 2.2 CONFIG REQUIRED)
find_package(Eigen3 3.4 CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C CXX HL)
find_package(yaml-cpp CONFIG REQUIRED)
find_package(CURL REQUIRED)
find_package(muparser CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)

# hdf5 through one interface target (findhdf5 module, four libraries). engine/io uses the C
# and HL C APIs only; the C++ libraries (hdf5_cpp, hdf5_hl_cpp) are linked because SPEC §2
# asks for all four to be.
add_library(lemca_hdf5 INTERFACE)
target_include_directories(lemca_hdf5 SYSTEM INTERFACE ${HDF5_INCLUDE_DIRS})
target_link_libraries(lemca_hdf5 INTERFACE ${HDF5_HL_LIBRARIES} ${HDF5_CXX_LIBRARIES}
                      ${HDF5_LIBRARIES})
target_compile_definitions(lemca_hdf5 INTERFACE ${HDF5_DEFINITIONS})

# the code version stamped into fingerprints and hdf5 files: `git describe` at every build
# (a configure-time value went stale after the next commit), into
# generated/engine/core/lemca_version.h of the build tree.
set(LEMCA_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/engine/core/lemca_version.h)
add_custom_target(lemca_version
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                          -DOUTPUT=${LEMCA_VERSION_HEADER} -P
                          ${CMAKE_SOURCE_DIR}/scripts/write_version.cmake
                  BYPRODUCTS ${LEMCA_VERSION_HEADER}
                  VERBATIM)

# every folder owns its CMakeLists.txt; a folder is added once it has one.
# the order is the dependency order: engine, tasks (task registry), jobs (cli), tests.
set(LEMCA_MODULES
    engine/core engine/design engine/nn engine/io engine/llm engine/sim engine/eval
    engine/rl engine/planners tasks jobs)
foreach(module ${LEMCA_MODULES})
  if(EXISTS ${CMAKE_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

# cmake --install: the binary in bin/, the data it reads at run time (engine/core/
# data_dirs.h) in share/lemca/.
if(TARGET lemca)
  install(TARGETS lemca RUNTIME DESTINATION bin)
  install(DIRECTORY tasks prompts scripts DESTINATION share/lemca USE_SOURCE_PERMISSIONS)
  install(DIRECTORY jobs/report/templates DESTINATION share/lemca/jobs/report)
endif()

if(LEMCA_BUILD_TESTS)
  find_package(Catch2 2 CONFIG REQUIRED)
  include(CTest)
  include(Catch)
  add_subdirectory(tests)
endif()
