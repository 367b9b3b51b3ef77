# Writes the code version into version.cpp at every build (not only at configure time), so
# that the version stored in run files is the commit that was built, also after a `git pull`
# and a plain rebuild. The file is replaced only when the version changed: an unchanged tree
# recompiles nothing.
#   cmake -DSOURCE_DIR=... -DPROJECT_VERSION=... -DTEMPLATE=... -DOUTPUT=... -P write_version.cmake
execute_process(COMMAND git describe --always --dirty --tags
  WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE DENSUS_GIT_VERSION
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT DENSUS_GIT_VERSION)
  set(DENSUS_GIT_VERSION "unknown")
endif()
set(DENSUS_VERSION_STRING "${PROJECT_VERSION}+${DENSUS_GIT_VERSION}")
configure_file(${TEMPLATE} ${OUTPUT}.tmp @ONLY)
execute_process(COMMAND ${CMAKE_COMMAND} -E copy_if_different ${OUTPUT}.tmp ${OUTPUT})
file(REMOVE ${OUTPUT}.tmp)
