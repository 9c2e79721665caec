# Writes OUT, a header defining GRANRHEO_VERSION as the source tree's `git describe --always
# --dirty` (or "unknown" outside a git checkout). Run at every build (the granrheo_version
# target), it rewrites OUT only when the version changed, so that the version stored in result
# and checkpoint files is that of the build, not of the last configure.
execute_process(COMMAND git describe --always --dirty
                WORKING_DIRECTORY "${SRC}"
                OUTPUT_VARIABLE version OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT version)
  set(version "unknown")
endif()
set(text "#pragma once\n// Generated at build time by cmake/version.cmake: the source's git describe.\n#define GRANRHEO_VERSION \"${version}\"\n")
set(old "")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()
