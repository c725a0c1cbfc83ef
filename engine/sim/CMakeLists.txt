# lemca_sim: the task-generic batch engine (task_env.h interface, batch_env.h, mode observations)
# and the mujoco task base (mujoco/).
file(GLOB LEMCA_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/mujoco/*.cc)
add_library(lemca_sim STATIC ${LEMCA_SIM_SOURCES})
target_link_libraries(lemca_sim PUBLIC lemca_core lemca_design lemca_io TBB::tbb Eigen3::Eigen mujoco::mujoco)
