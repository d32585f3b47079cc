configure_file(include/seep/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/seep/version.hpp @ONLY)

add_library(seep
  src/scene_schema.cpp
  src/scene_parse.cpp
  src/run_file.cpp
  src/checkpoint.cpp
  src/metric_records.cpp
  src/amg_vcycle.cpp
  src/hypre_system.cpp
  src/ppe_solvers.cpp
  src/simulation.cpp
)
add_library(seep::seep ALIAS seep)
seep_git_commit_source(seep seep)
target_include_directories(seep PUBLIC include ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(seep
  PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE seep_warnings SuiteSparse::CHOLMOD tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
          HDF5::HDF5 HYPRE::HYPRE ${CMAKE_DL_LIBS})

add_executable(seepsph app/main.cpp)
target_link_libraries(seepsph PRIVATE seep seep_warnings CLI11::CLI11)
