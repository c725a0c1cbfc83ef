# lemca_jobs: the generation pipeline (stages, scheduler, executors) and the lemca cli.
set(LEMCA_LIBS "")
foreach(lib lemca_core lemca_design lemca_nn lemca_io lemca_llm lemca_sim lemca_eval lemca_rl
            lemca_planners lemca_tasks)
  if(TARGET ${lib})
    list(APPEND LEMCA_LIBS ${lib})
  endif()
endforeach()

# the run (config, tree, driver) at the top; scheduler/, search/, stages/, report/, bo/ below.
file(GLOB LEMCA_JOBS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/scheduler/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/search/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/stages/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/report/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/bo/*.cc)
if(LEMCA_JOBS_SOURCES)
  add_library(lemca_jobs STATIC ${LEMCA_JOBS_SOURCES})
  target_link_libraries(lemca_jobs PUBLIC ${LEMCA_LIBS} nlohmann_json::nlohmann_json TBB::tbb)
  list(APPEND LEMCA_LIBS lemca_jobs)
endif()

# the cli: sub-commands are compiled into the executable so their registrars are kept.
file(GLOB LEMCA_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
add_executable(lemca ${LEMCA_CLI_SOURCES})
target_link_libraries(lemca PRIVATE ${LEMCA_LIBS} CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(lemca PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
