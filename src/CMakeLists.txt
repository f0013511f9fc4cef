# prsls::core, the library: everything but the command line. Its headers are included as
# "prsls/<concern>/<header>.hpp", in the source tree through a link of the build tree's
# include/prsls to this folder, once installed from <prefix>/include/prsls.
add_library(prsls_core
  scenario/input_error.cpp
  scenario/units.cpp
  scenario/output_units.cpp
  scenario/text.cpp
  scenario/input_file.cpp
  scenario/data_directory.cpp
  scenario/scenario.cpp
  scenario/quantities.cpp
  scenario/scenario_loader.cpp
  physics/gas_law.cpp
  physics/parachute.cpp
  physics/three_mass_system.cpp
  physics/three_mass_rows.cpp
  physics/locked_descent.cpp
  physics/valve_flow.cpp
  numerics/dense_output.cpp
  results/run_result.cpp
  results/outcome.cpp
  results/summary.cpp
  results/history_columns.cpp
  analytic/linear_acceleration_scheme.cpp
  analytic/descent.cpp
  analytic/adaptive_scheme.cpp
  multibody/model_description.cpp
  multibody/force_elements.cpp
  multibody/force_registry.cpp
  multibody/assembled_system.cpp
  multibody/sampling.cpp
  multibody/piston_stops.cpp
  multibody/simbody_engine.cpp
  engines/run_engine.cpp
  touchdown/impact_curve.cpp
  touchdown/activation_study.cpp
  compare/comparison.cpp
  validation/validation.cpp
  output/number_format.cpp
  output/atomic_file.cpp
  output/output_folder.cpp
  output/run_files.cpp
  output/comparison_files.cpp
  output/activation_files.cpp
  output/design_files.cpp
  output/validation_files.cpp
  output/sweep_files.cpp
  output/run_table.cpp
  output/plots.cpp
  output/report.cpp
  sweep/sweep_plan.cpp
  sweep/case_study.cpp
  sweep/design.cpp
  sweep/distributed.cpp
  sweep/sweep_csv.cpp
  sweep/sweep_statistics.cpp
  sweep/sweep_runner.cpp
)
add_library(prsls::core ALIAS prsls_core)
set_target_properties(prsls_core PROPERTIES OUTPUT_NAME prsls EXPORT_NAME core VERSION ${PROJECT_VERSION}
                                            SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})

set(PRSLS_BUILD_INCLUDEDIR ${PROJECT_BINARY_DIR}/include)
file(MAKE_DIRECTORY ${PRSLS_BUILD_INCLUDEDIR})
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${PRSLS_BUILD_INCLUDEDIR}/prsls SYMBOLIC)
target_include_directories(prsls_core PUBLIC $<BUILD_INTERFACE:${PRSLS_BUILD_INCLUDEDIR}>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(prsls_core SYSTEM PRIVATE ${UDUNITS2_INCLUDE_DIR})
target_compile_options(prsls_core PRIVATE ${PRSLS_WARNINGS})
# A shared library's functions may be replaced at load time (ELF interposition), so the compiler
# may neither inline nor call directly one function of the library from another: every call
# goes through the PLT. Nothing replaces ours, and the integrators' inner loops call across
# functions at every stage; this lets them inline (the same arithmetic, the same bits).
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-fno-semantic-interposition PRSLS_HAS_NO_SEMANTIC_INTERPOSITION)
if(PRSLS_HAS_NO_SEMANTIC_INTERPOSITION)
  target_compile_options(prsls_core PRIVATE -fno-semantic-interposition)
endif()
# Debian builds Simbody without NDEBUG, and some of its inline header code differs with it (its
# State's cache bookkeeping): objects compiled with NDEBUG against its headers crashed inside
# realizeTopology. So whatever the build type, code that includes them keeps asserts: this
# library and, through its interface, whoever builds on it.
target_compile_options(prsls_core PUBLIC -UNDEBUG)
# Where the bundled models and scenarios are, relative to the library itself (as installed, and
# in the build tree, which mirrors the installation).
file(RELATIVE_PATH PRSLS_DATA_FROM_LIBRARY ${CMAKE_INSTALL_FULL_LIBDIR} ${CMAKE_INSTALL_FULL_DATADIR}/prsls)
target_compile_definitions(prsls_core PRIVATE PRSLS_VERSION="${PROJECT_VERSION}"
                                              PRSLS_DATA_FROM_LIBRARY="${PRSLS_DATA_FROM_LIBRARY}")
# PUBLIC: what the public headers include (Simbody in multibody/, yaml-cpp in sweep/, JSON in
# output/); PRIVATE: what only the sources use.
target_link_libraries(prsls_core
  PUBLIC nlohmann_json::nlohmann_json yaml-cpp SimTKsimbody SimTKmath SimTKcommon
  PRIVATE Boost::boost ${UDUNITS2_LIBRARY} urdfdom::urdfdom_model Eigen3::Eigen ${CMAKE_DL_LIBS})

# MPI (Debian's OpenMPI) only where found: `mpirun -np N prsls sweep ...`.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  target_compile_definitions(prsls_core PRIVATE PRSLS_WITH_MPI)
  target_link_libraries(prsls_core PRIVATE MPI::MPI_CXX)
  message(STATUS "prsls: building with MPI (${MPI_CXX_LIBRARY_VERSION_STRING})")
else()
  message(STATUS "prsls: MPI not found; sweeps run on one machine")
endif()

# The command line: its own target, thin over the library.
add_executable(prsls
  cli/main.cpp
  cli/options.cpp
  cli/run_command.cpp
  cli/compare_command.cpp
  cli/activation_command.cpp
  cli/plot_command.cpp
  cli/sweep_command.cpp
  cli/design_command.cpp
  cli/validate_command.cpp
)
target_compile_options(prsls PRIVATE ${PRSLS_WARNINGS})
target_compile_definitions(prsls PRIVATE PRSLS_VERSION="${PROJECT_VERSION}")
target_link_libraries(prsls PRIVATE prsls::core CLI11::CLI11)
file(RELATIVE_PATH PRSLS_LIBRARY_FROM_BINARY ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set_target_properties(prsls PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
                                       INSTALL_RPATH "$ORIGIN/${PRSLS_LIBRARY_FROM_BINARY}")

# Installation: the program, the library and its headers, a CMake package
# (find_package(prsls CONFIG) gives prsls::core), and the bundled data under share/prsls.
include(CMakePackageConfigHelpers)
install(TARGETS prsls_core EXPORT prslsTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT Runtime NAMELINK_COMPONENT Development
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT Development)
install(TARGETS prsls RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT Runtime)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/prsls COMPONENT Development
        FILES_MATCHING PATTERN "*.hpp" PATTERN "cli" EXCLUDE PATTERN "package" EXCLUDE)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models DESTINATION ${CMAKE_INSTALL_DATADIR}/prsls COMPONENT Runtime)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/assets/scenarios ${PROJECT_SOURCE_DIR}/assets/sweeps
                  ${PROJECT_SOURCE_DIR}/assets/reference
        DESTINATION ${CMAKE_INSTALL_DATADIR}/prsls COMPONENT Runtime)
install(FILES ${PROJECT_SOURCE_DIR}/docs/theory.md ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR}
        COMPONENT Runtime)
set(PRSLS_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/prsls)
install(EXPORT prslsTargets NAMESPACE prsls:: DESTINATION ${PRSLS_CMAKE_DIR} COMPONENT Development)
set(PRSLS_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/prsls)
configure_package_config_file(package/prslsConfig.cmake.in ${PROJECT_BINARY_DIR}/prslsConfig.cmake
                              INSTALL_DESTINATION ${PRSLS_CMAKE_DIR} PATH_VARS PRSLS_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/prslsConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/prslsConfig.cmake ${PROJECT_BINARY_DIR}/prslsConfigVersion.cmake
        DESTINATION ${PRSLS_CMAKE_DIR} COMPONENT Development)
