# lemca_eval: evaluation of any controller (episodes, statistics, rollouts.h5 + metrics.h5).
file(GLOB LEMCA_EVAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(lemca_eval STATIC ${LEMCA_EVAL_SOURCES})
target_link_libraries(lemca_eval PUBLIC lemca_core lemca_design lemca_io lemca_sim yaml-cpp)
