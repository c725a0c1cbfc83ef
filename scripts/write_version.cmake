# Writes OUTPUT (a header defining LEMCA_GIT_VERSION) from `git describe` of SOURCE_DIR, and
# rewrites it only when the version changed, so an unchanged tree recompiles nothing.
# Run at every build (the lemca_version target): a commit or an edit shows in the next
# binary's fingerprints and hdf5 files without reconfiguring.
execute_process(COMMAND git describe --always --dirty --abbrev=12
                WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE version
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT version)
  set(version "unknown")
endif()
set(text "#pragma once\n#define LEMCA_GIT_VERSION \"${version}\"\n")
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} old)
endif()
if(NOT "${old}" STREQUAL "${text}")
  file(WRITE ${OUTPUT} "${text}")
endif()
