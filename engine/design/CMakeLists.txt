# lemca_design: design files (strict yaml), predicates, mode state machine, validation.
file(GLOB LEMCA_DESIGN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(NOT LEMCA_DESIGN_SOURCES)
  return()
endif()
add_library(lemca_design STATIC ${LEMCA_DESIGN_SOURCES})
target_link_libraries(lemca_design PUBLIC lemca_core yaml-cpp muparser::muparser)
