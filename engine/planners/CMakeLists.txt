# lemca_planners: per-mode planners behind the controller seam (MPPI for clutter-nav).
file(GLOB LEMCA_PLANNERS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(lemca_planners STATIC ${LEMCA_PLANNERS_SOURCES})
target_link_libraries(lemca_planners PUBLIC lemca_core lemca_design lemca_sim TBB::tbb
                      yaml-cpp)
# the rollout kernel and the normal draws: full vectoriser and sqrt without errno (its clones pick the isa).
set_source_files_properties(mppi_rollout.cc normal_batch.cc PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno")
