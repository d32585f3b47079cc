# seep_git_commit_source(TARGET NAMESPACE): adds to TARGET a generated source that defines
# NAMESPACE::git_commit (const char* const), refreshed at every build by WriteGitCommit.cmake,
# so records, run files and --version name the commit that was compiled, not the one CMake was
# configured at.
include_guard(GLOBAL)
find_package(Git QUIET)
set(seep_git_commit_script ${CMAKE_CURRENT_LIST_DIR}/WriteGitCommit.cmake)

function(seep_git_commit_source target namespace)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${target}_git_commit.cpp)
  set(args -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DOUTPUT=${out} -DNAMESPACE=${namespace}
           -DGIT_EXECUTABLE=${GIT_EXECUTABLE})
  # Once now, so the source exists when the build system is generated.
  execute_process(COMMAND ${CMAKE_COMMAND} ${args} -P ${seep_git_commit_script})
  add_custom_target(${target}_git_commit
                    COMMAND ${CMAKE_COMMAND} ${args} -P ${seep_git_commit_script}
                    BYPRODUCTS ${out} COMMENT "Git commit of ${target}" VERBATIM)
  target_sources(${target} PRIVATE ${out})
  add_dependencies(${target} ${target}_git_commit)
endfunction()
