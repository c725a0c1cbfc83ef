# lemca_core: errors, rng streams, mujoco error handlers, atomic file publish, strict yaml helpers.
file(GLOB LEMCA_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(lemca_core STATIC ${LEMCA_CORE_SOURCES})
target_include_directories(lemca_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(lemca_core PUBLIC mujoco::mujoco yaml-cpp fmt::fmt)
target_compile_definitions(lemca_core PRIVATE LEMCA_GIT_VERSION="${LEMCA_GIT_VERSION}")
