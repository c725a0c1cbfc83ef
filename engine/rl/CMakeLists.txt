# lemca_rl: MSC-PPO (budgets, rollouts, gae, label smoothing, phasic updates, three stages),
# the msc-ppo synthesizer and controller. task-generic: it never links the task registry.
file(GLOB LEMCA_RL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(NOT LEMCA_RL_SOURCES)
  return()
endif()
add_library(lemca_rl STATIC ${LEMCA_RL_SOURCES})
target_link_libraries(lemca_rl PUBLIC lemca_core lemca_design lemca_nn lemca_io lemca_sim
                      lemca_eval TBB::tbb Eigen3::Eigen yaml-cpp)
