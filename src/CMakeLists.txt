# The model library: everything but main(). Tests link against it.
add_library(prsls_core
  scenario/input_error.cpp
  scenario/units.cpp
  scenario/text.cpp
  scenario/scenario.cpp
  scenario/scenario_loader.cpp
  physics/gas_law.cpp
  physics/parachute.cpp
  physics/three_mass_system.cpp
  analytic/linear_acceleration_scheme.cpp
  analytic/descent.cpp
  analytic/adaptive_scheme.cpp
  physics/locked_descent.cpp
  results/run_result.cpp
  results/summary.cpp
  output/number_format.cpp
  output/atomic_file.cpp
  output/output_folder.cpp
  output/report_units.cpp
  output/run_files.cpp
  output/comparison_files.cpp
  output/activation_files.cpp
  output/run_table.cpp
  output/plots.cpp
  output/report.cpp
  compare/comparison.cpp
  multibody/model_description.cpp
  physics/valve_flow.cpp
  multibody/force_elements.cpp
  multibody/force_registry.cpp
  numerics/dense_output.cpp
  touchdown/impact_curve.cpp
  touchdown/activation_study.cpp
  multibody/simbody_engine.cpp
  sweep/sweep_plan.cpp
  sweep/case_study.cpp
  sweep/design.cpp
  sweep/distributed.cpp
  sweep/sweep_csv.cpp
  sweep/sweep_runner.cpp
  validation/validation.cpp
  cli/commands.cpp
)
target_include_directories(prsls_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(prsls_core SYSTEM PRIVATE ${UDUNITS2_INCLUDE_DIR})
target_compile_options(prsls_core PRIVATE ${PRSLS_WARNINGS})
target_compile_definitions(prsls_core PRIVATE
  PRSLS_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
  PRSLS_VERSION="${PROJECT_VERSION}")
target_link_libraries(prsls_core
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp CLI11::CLI11 Boost::boost ${UDUNITS2_LIBRARY}
          SimTKsimbody SimTKmath SimTKcommon urdfdom::urdfdom_model Eigen3::Eigen)

# MPI (Debian's OpenMPI) only where found: `mpirun -np N prsls sweep ...`.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  target_compile_definitions(prsls_core PRIVATE PRSLS_WITH_MPI)
  target_link_libraries(prsls_core PRIVATE MPI::MPI_CXX)
  message(STATUS "prsls: building with MPI (${MPI_CXX_LIBRARY_VERSION_STRING})")
else()
  message(STATUS "prsls: MPI not found; sweeps run on one machine")
endif()

add_executable(prsls cli/main.cpp)
target_compile_options(prsls PRIVATE ${PRSLS_WARNINGS})
target_link_libraries(prsls PRIVATE prsls_core)
set_target_properties(prsls PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
