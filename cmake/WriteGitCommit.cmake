# Run at every build (cmake -P, by seep_git_commit_source in GitCommit.cmake): writes OUTPUT, a
# C++ source defining NAMESPACE::git_commit, the commit the build compiled: 12 hex digits, with
# "-dirty" when tracked files differ from it, "unknown" without git. OUTPUT is rewritten only
# when that changes, so an unchanged tree recompiles nothing.
set(commit unknown)
if(GIT_EXECUTABLE)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD
                  WORKING_DIRECTORY ${SOURCE_DIR} RESULT_VARIABLE failed
                  OUTPUT_VARIABLE head OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT failed AND head)
    set(commit ${head})
    # status, unlike diff-index, refreshes the index first (a touched file is not a change).
    execute_process(COMMAND ${GIT_EXECUTABLE} status --porcelain --untracked-files=no
                    WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE dirty ERROR_QUIET)
    if(dirty)
      string(APPEND commit -dirty)
    endif()
  endif()
endif()
string(CONCAT text "// Generated at build time by cmake/WriteGitCommit.cmake.\n"
       "namespace ${NAMESPACE} {\nextern const char* const git_commit;\n"
       "const char* const git_commit = \"${commit}\";\n} // namespace ${NAMESPACE}\n")
set(old "")
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} old)
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUTPUT} "${text}")
endif()
