# lemca_llm: openai-compatible chat client (libcurl), usage metering, prompt templates,
# designer replies (search/replace blocks, full yaml). its test fakes (a scripted client, a
# local chat server) are tests/support's.
file(GLOB LEMCA_LLM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(lemca_llm STATIC ${LEMCA_LLM_SOURCES})

target_include_directories(lemca_llm PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(lemca_llm PUBLIC lemca_core lemca_io CURL::libcurl nlohmann_json::nlohmann_json)

