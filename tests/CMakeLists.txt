# one catch2 binary per source module, mirroring engine/ jobs/ tasks/: tests/<module>/ and its
# subfolders (tests/jobs/stages/ for jobs/stages/), every *_test.cc in them.
# each links every lemca library that exists and tests/main.cc (installs the mujoco handlers).
set(LEMCA_LIBS "")
foreach(lib lemca_core lemca_design lemca_nn lemca_io lemca_llm lemca_sim lemca_eval lemca_rl
            lemca_planners lemca_tasks lemca_jobs)
  if(TARGET ${lib})
    list(APPEND LEMCA_LIBS ${lib})
  endif()
endforeach()

set(LEMCA_CLI_TESTS test_tasks test_jobs)

add_library(lemca_test_main OBJECT main.cc)
target_link_libraries(lemca_test_main PUBLIC Catch2::Catch2 lemca_core)

# tests/support: fakes at the boundaries we do not own (a scripted LLM client, a local
# OpenAI-compatible chat server on cpp-httplib), linked by the tests only, never by lemca.
# debian's cpp-httplib is the compiled split build; its pkg-config file carries the feature
# defines the library was built with, which every includer must share.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LEMCA_CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
file(GLOB LEMCA_TEST_SUPPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cc)
add_library(lemca_test_support STATIC ${LEMCA_TEST_SUPPORT_SOURCES})
target_include_directories(lemca_test_support PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(lemca_test_support PUBLIC lemca_core lemca_llm nlohmann_json::nlohmann_json
                      PkgConfig::LEMCA_CPP_HTTPLIB)

foreach(folder ${LEMCA_MODULES})
  file(GLOB_RECURSE test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cc)
  # ctest splits test names on ";": refuse such a name at configure time, naming the file.
  foreach(source ${test_sources})
    file(STRINGS ${source} bad_names REGEX "TEST_CASE\\(\"[^\"]*;")
    if(bad_names)
      message(FATAL_ERROR "${source}: a test name contains ';' (ctest cannot run it): ${bad_names}")
    endif()
  endforeach()
  if(test_sources)
    string(REPLACE "/" "_" test_name "test_${folder}")
    add_executable(${test_name} ${test_sources} $<TARGET_OBJECTS:lemca_test_main>)
    target_link_libraries(${test_name} PRIVATE Catch2::Catch2 ${LEMCA_LIBS} lemca_test_support)
    target_include_directories(${test_name} PRIVATE ${CMAKE_SOURCE_DIR})
    target_compile_definitions(${test_name} PRIVATE LEMCA_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                               LEMCA_BINARY_DIR="${CMAKE_BINARY_DIR}")
    # --warn NoTests: a name ctest cannot pass through (e.g. one with ";") fails instead of
    # passing without running anything. ctest label `fast` (make test-fast): the hermetic
    # tests; `slow`: those tagged [slow], which start a child process (lemca, python, git,
    # h5dump, make, chromium, slurm, or a fork) or train a controller.
    catch_discover_tests(${test_name} TEST_SPEC "~[slow]" TEST_PREFIX "${folder}: "
                         EXTRA_ARGS --warn NoTests PROPERTIES TIMEOUT 600 LABELS fast)
    set(has_slow FALSE)
    foreach(source ${test_sources})
      file(STRINGS ${source} slow_tags REGEX "\\[slow\\]")
      if(slow_tags)
        set(has_slow TRUE)
      endif()
    endforeach()
    if(has_slow)
      catch_discover_tests(${test_name} TEST_SPEC "[slow]" TEST_PREFIX "${folder}: "
                           EXTRA_ARGS --warn NoTests PROPERTIES TIMEOUT 600 LABELS slow)
    endif()
    # tests that run build/lemca (the cli, clutter-nav runs, the pipeline): the binary is built with them, so
    # any build that makes the test binary (make test, cmake --build) makes a current lemca.
    if(TARGET lemca AND test_name IN_LIST LEMCA_CLI_TESTS)
      add_dependencies(${test_name} lemca)
    endif()
  endif()
endforeach()

# make bench: tests/bench/bench_*.cc into one json-lines benchmark binary at build/lemca_bench.
file(GLOB LEMCA_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cc)
add_executable(lemca_bench ${LEMCA_BENCH_SOURCES})
target_link_libraries(lemca_bench PRIVATE ${LEMCA_LIBS} nlohmann_json::nlohmann_json TBB::tbb)
target_include_directories(lemca_bench PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(lemca_bench PRIVATE LEMCA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(lemca_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
