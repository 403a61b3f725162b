# Writes version.cpp with the current git hash at build time; configure_file
# leaves the file untouched when nothing changed, so nothing recompiles.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${REPO}
  OUTPUT_VARIABLE DCA_GIT_HASH OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT DCA_GIT_HASH)
  set(DCA_GIT_HASH "unknown")
endif()
execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${REPO}
  OUTPUT_VARIABLE DCA_DIRTY OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(DCA_DIRTY)
  set(DCA_GIT_HASH "${DCA_GIT_HASH}-dirty")
endif()
set(PROJECT_VERSION ${VERSION})
set(CMAKE_BUILD_TYPE ${BUILD_TYPE})
configure_file(${SRC} ${DST} @ONLY)
