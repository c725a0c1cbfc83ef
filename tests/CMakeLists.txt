# one catch2 binary per source folder, mirroring engine/ jobs/ tasks/ (tests/<folder>/*_test.cc).
# each links every lemca library that exists and tests/main.cc (installs the mujoco handlers).
set(LEMCA_LIBS "")
foreach(lib lemca_core lemca_design lemca_nn lemca_io lemca_llm lemca_sim lemca_rl
            lemca_planners lemca_tasks lemca_jobs)
  if(TARGET ${lib})
    list(APPEND LEMCA_LIBS ${lib})
  endif()
endforeach()

add_library(lemca_test_main OBJECT main.cc)
target_link_libraries(lemca_test_main PUBLIC Catch2::Catch2 lemca_core)

foreach(folder ${LEMCA_MODULES})
  file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cc)
  if(test_sources)
    string(REPLACE "/" "_" test_name "test_${folder}")
    add_executable(${test_name} ${test_sources} $<TARGET_OBJECTS:lemca_test_main>)
    target_link_libraries(${test_name} PRIVATE Catch2::Catch2 ${LEMCA_LIBS})
    target_include_directories(${test_name} PRIVATE ${CMAKE_SOURCE_DIR})
    target_compile_definitions(${test_name} PRIVATE LEMCA_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                               LEMCA_BINARY_DIR="${CMAKE_BINARY_DIR}")
    catch_discover_tests(${test_name} TEST_PREFIX "${folder}: "
                         PROPERTIES TIMEOUT 600)
  endif()
endforeach()
