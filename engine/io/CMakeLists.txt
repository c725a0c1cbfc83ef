# lemca_io: hdf5 files (atomic publish, format stamps, datasets, attributes, tables) and the
# typed artifact schemas: checkpoint, train log, rollouts, metrics, archive.
file(GLOB LEMCA_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(lemca_io STATIC ${LEMCA_IO_SOURCES})
target_link_libraries(lemca_io PUBLIC lemca_core lemca_hdf5)
