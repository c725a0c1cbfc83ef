# lemca_tasks: the task registry and every task family (tasks/<task>/).
file(GLOB LEMCA_TASKS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cc)
set(LEMCA_TASK_DEPS lemca_core lemca_design)
foreach(lib lemca_io lemca_sim lemca_planners)
  if(TARGET ${lib})
    list(APPEND LEMCA_TASK_DEPS ${lib})
  endif()
endforeach()
if(NOT LEMCA_TASKS_SOURCES)
  return()
endif()
add_library(lemca_tasks STATIC ${LEMCA_TASKS_SOURCES})
target_link_libraries(lemca_tasks PUBLIC ${LEMCA_TASK_DEPS} mujoco::mujoco Eigen3::Eigen TBB::tbb)
