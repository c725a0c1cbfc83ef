# lemca_core: errors, rng streams, mujoco error handlers, atomic file publish, strict yaml helpers.
file(GLOB LEMCA_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(lemca_core STATIC ${LEMCA_CORE_SOURCES})
target_include_directories(lemca_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(lemca_core PUBLIC mujoco::mujoco yaml-cpp fmt::fmt)
# check.cc includes engine/core/lemca_version.h (LEMCA_GIT_VERSION), which the lemca_version
# target writes into the build tree at every build.
add_dependencies(lemca_core lemca_version)
target_include_directories(lemca_core PRIVATE ${CMAKE_BINARY_DIR}/generated)
