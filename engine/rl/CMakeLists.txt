# lemca_rl: MSC-PPO (budgets, rollouts, gae, label smoothing, phasic updates, three stages),
# evaluation and the oracle. the nn, io, sim and tasks libraries are linked once they exist.
file(GLOB LEMCA_RL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(NOT LEMCA_RL_SOURCES)
  return()
endif()
add_library(lemca_rl STATIC ${LEMCA_RL_SOURCES})
target_link_libraries(lemca_rl PUBLIC lemca_core lemca_design TBB::tbb Eigen3::Eigen yaml-cpp
                      $<TARGET_NAME_IF_EXISTS:lemca_nn> $<TARGET_NAME_IF_EXISTS:lemca_io>
                      $<TARGET_NAME_IF_EXISTS:lemca_sim> $<TARGET_NAME_IF_EXISTS:lemca_tasks>)
