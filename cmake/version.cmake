# cinemesh_version: the version every program's --version prints, "cinemesh-master 0.1.0
# (git 168c52b)", from PROJECT_VERSION and the commit the tree was built from.
#
# Included from common/CMakeLists.txt, it defines the library. The commit goes into one
# generated file (version.cpp, from common/src/version.cpp.in), written at configure time
# and again on every build by the target cinemesh_version_stamp, which runs this file as a
# script:
#   cmake -DSOURCE_DIR=... -DTEMPLATE=... -DOUTPUT=... -DVERSION=... -DGIT_EXECUTABLE=... -P version.cmake
# The file is rewritten only when its text changes, so a build at the same commit compiles
# nothing, and a new commit compiles that one file (and relinks the programs).
#
# The commit is `git rev-parse --short HEAD`, with "-dirty" when tracked files differ from
# HEAD; "unknown" without git or outside a git work tree (a source tarball).

# Writes OUTPUT from TEMPLATE with CINEMESH_VERSION and CINEMESH_GIT_COMMIT, if it changed.
function(cinemesh_write_version source_dir template output version git)
  set(commit "unknown")
  if(git AND EXISTS "${source_dir}/.git")
    execute_process(COMMAND "${git}" rev-parse --short HEAD
                    WORKING_DIRECTORY "${source_dir}"
                    RESULT_VARIABLE failed OUTPUT_VARIABLE head OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(NOT failed AND head MATCHES "^[0-9a-f]+$")
      set(commit "${head}")
      # --no-optional-locks: only read the repository (plain `git status` may rewrite the index).
      execute_process(COMMAND "${git}" --no-optional-locks status --porcelain --untracked-files=no
                      WORKING_DIRECTORY "${source_dir}"
                      RESULT_VARIABLE failed OUTPUT_VARIABLE changes ERROR_QUIET)
      if(NOT failed AND NOT changes STREQUAL "")
        string(APPEND commit "-dirty")
      endif()
    endif()
  endif()
  set(CINEMESH_VERSION "${version}")
  set(CINEMESH_GIT_COMMIT "${commit}")
  # configure_file leaves an unchanged file (and its time stamp) alone.
  configure_file("${template}" "${output}" @ONLY)
endfunction()

if(CMAKE_SCRIPT_MODE_FILE)
  # Build time: the stamp target's command.
  cinemesh_write_version("${SOURCE_DIR}" "${TEMPLATE}" "${OUTPUT}" "${VERSION}" "${GIT_EXECUTABLE}")
else()
  find_package(Git QUIET)
  set(cinemesh_version_template "${CMAKE_CURRENT_SOURCE_DIR}/src/version.cpp.in")
  set(cinemesh_version_cpp "${CMAKE_CURRENT_BINARY_DIR}/version.cpp")
  # Configure time: the file exists before the first build.
  cinemesh_write_version("${PROJECT_SOURCE_DIR}" "${cinemesh_version_template}" "${cinemesh_version_cpp}"
                         "${PROJECT_VERSION}" "${GIT_EXECUTABLE}")
  # Build time: HEAD may have moved since. Always run; BYPRODUCTS lets Ninja see that the
  # file kept its time stamp (restat), so nothing recompiles at the same commit.
  add_custom_target(cinemesh_version_stamp
    COMMAND "${CMAKE_COMMAND}" "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}" "-DTEMPLATE=${cinemesh_version_template}"
            "-DOUTPUT=${cinemesh_version_cpp}" "-DVERSION=${PROJECT_VERSION}" "-DGIT_EXECUTABLE=${GIT_EXECUTABLE}"
            -P "${CMAKE_CURRENT_LIST_FILE}"
    BYPRODUCTS "${cinemesh_version_cpp}"
    COMMENT "Checking the git commit for --version"
    VERBATIM)
  add_library(cinemesh_version src/version.cpp "${cinemesh_version_cpp}")
  add_dependencies(cinemesh_version cinemesh_version_stamp)
  target_include_directories(cinemesh_version PUBLIC include)
  target_link_libraries(cinemesh_version PRIVATE cinemesh_warnings)
endif()
