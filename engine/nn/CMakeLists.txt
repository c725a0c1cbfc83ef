# lemca_nn: batched float32 mlps on flat parameter buffers, policy/critic/monitor heads, losses,
# nadamw and running observation statistics (README.md in this folder).
file(GLOB LEMCA_NN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(lemca_nn STATIC ${LEMCA_NN_SOURCES})
target_link_libraries(lemca_nn PUBLIC lemca_core TBB::tbb PRIVATE Eigen3::Eigen)

# the gemms are 3-4x faster with the host's vector units (avx-512 here) than with the sse2
# baseline. unless the whole build already targets a cpu, compile only this library for the
# host, and pin eigen's heap alignment to the sse2 value (16 bytes) so that eigen's inline
# allocation helpers stay interchangeable with those of the other libraries (eigen's documented
# way to mix simd levels in one program). eigen never appears in a public header of this folder.
option(LEMCA_NN_NATIVE "compile lemca_nn for the build host's cpu" ON)
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-march=native LEMCA_HAS_MARCH_NATIVE)
if(LEMCA_NN_NATIVE AND LEMCA_HAS_MARCH_NATIVE AND NOT CMAKE_CXX_FLAGS MATCHES "-march=")
  target_compile_options(lemca_nn PRIVATE -march=native)
  target_compile_definitions(lemca_nn PRIVATE EIGEN_MAX_ALIGN_BYTES=16)
endif()
# -fno-math-errno lets sqrt vectorise in the optimizer loop (nothing here reads errno).
# gcc 12 reports false (maybe-)uninitialized warnings inside its own avx-512 intrinsics
# (_mm256_undefined_pd) wherever eigen reduces a packet.
target_compile_options(lemca_nn PRIVATE -O3 -fno-math-errno -Wno-uninitialized
                       -Wno-maybe-uninitialized)
