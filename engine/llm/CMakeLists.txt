# lemca_llm: openai-compatible chat client (libcurl), usage metering, prompt templates,
# designer replies (search/replace blocks, full yaml) and a local scripted chat server.
file(GLOB LEMCA_LLM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(lemca_llm STATIC ${LEMCA_LLM_SOURCES})

# debian's cpp-httplib is the compiled split build; its pkg-config file carries the feature
# defines the library was built with, which every includer must share.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LEMCA_CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

target_include_directories(lemca_llm PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(lemca_llm PUBLIC lemca_core lemca_io CURL::libcurl nlohmann_json::nlohmann_json
                      PkgConfig::LEMCA_CPP_HTTPLIB)

