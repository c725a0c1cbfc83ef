# lemca_nn: batched float32 mlps on flat parameter buffers, policy/critic/monitor heads, losses,
# nadamw and running observation statistics (README.md in this folder).
#
# the numeric contract (README.md "Kernel levels"): the library is built three times from the
# same sources, once per x86-64 level (x86-64, x86-64-v3, x86-64-v4), as one shared library
# with one soname. the dynamic loader picks the highest level the cpu runs from the
# glibc-hwcaps/ folders next to the baseline copy (glibc >= 2.33), so every x86-64 runs the
# suite, and the results are bit-identical on every cpu that loads the same level. never
# -march=native: the host's own extensions and tuning are not part of any level.
file(GLOB LEMCA_NN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)

function(lemca_nn_level target level output_dir)
  add_library(${target} SHARED ${LEMCA_NN_SOURCES})
  set_target_properties(${target} PROPERTIES OUTPUT_NAME lemca_nn
                                             LIBRARY_OUTPUT_DIRECTORY ${output_dir})
  target_link_libraries(${target} PUBLIC lemca_core TBB::tbb PRIVATE Eigen3::Eigen)
  # eigen's heap alignment pinned to the sse2 value (16 bytes) keeps eigen's inline allocation
  # helpers interchangeable with those of the other (baseline) libraries; calls inside the
  # library bind to its own functions, never to a baseline copy of the same eigen template.
  target_compile_definitions(${target} PRIVATE EIGEN_MAX_ALIGN_BYTES=16
                                               LEMCA_NN_LEVEL="${level}")
  target_link_options(${target} PRIVATE -Wl,-Bsymbolic-functions)
  # -fno-math-errno lets sqrt vectorise in the optimizer loop (nothing here reads errno).
  # gcc 12 reports false (maybe-)uninitialized warnings inside its own avx-512 intrinsics
  # (_mm256_undefined_pd) wherever eigen reduces a packet.
  target_compile_options(${target} PRIVATE -march=${level} -mtune=generic -O3 -fno-math-errno
                         -Wno-uninitialized -Wno-maybe-uninitialized)
endfunction()

# the baseline copy is the one every target links; the two others are built with it.
lemca_nn_level(lemca_nn x86-64 ${CMAKE_CURRENT_BINARY_DIR})
foreach(level x86-64-v3 x86-64-v4)
  string(REPLACE "-" "_" suffix ${level})
  lemca_nn_level(lemca_nn_${suffix} ${level} ${CMAKE_CURRENT_BINARY_DIR}/glibc-hwcaps/${level})
  add_dependencies(lemca_nn lemca_nn_${suffix})
endforeach()
