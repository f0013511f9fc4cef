# prsls::core, the library: everything but the command line. Its headers live under src/prsls/
# and are included as "prsls/<concern>/<header>.hpp", in the source tree and once installed.
add_library(prsls_objects OBJECT
  prsls/scenario/input_error.cpp
  prsls/scenario/units.cpp
  prsls/scenario/output_units.cpp
  prsls/scenario/text.cpp
  prsls/scenario/input_file.cpp
  prsls/scenario/data_directory.cpp
  prsls/scenario/scenario.cpp
  prsls/scenario/quantities.cpp
  prsls/scenario/scenario_loader.cpp
  prsls/physics/gas_law.cpp
  prsls/physics/parachute.cpp
  prsls/physics/three_mass_system.cpp
  prsls/results/three_mass_rows.cpp
  prsls/physics/locked_descent.cpp
  prsls/physics/valve_flow.cpp
  prsls/physics/landing_pad.cpp
  prsls/results/landing_recorder.cpp
  prsls/numerics/dense_output.cpp
  prsls/numerics/radau_iia.cpp
  prsls/results/run_result.cpp
  prsls/results/outcome.cpp
  prsls/results/summary.cpp
  prsls/results/history_columns.cpp
  prsls/analytic/linear_acceleration_scheme.cpp
  prsls/analytic/descent.cpp
  prsls/analytic/adaptive_scheme.cpp
  prsls/analytic/altitude.cpp
  prsls/analytic/landing.cpp
  prsls/multibody/model_description.cpp
  prsls/multibody/force_elements.cpp
  prsls/multibody/force_registry.cpp
  prsls/multibody/plugins.cpp
  prsls/multibody/ground_contact.cpp
  prsls/multibody/assembled_system.cpp
  prsls/multibody/sampling.cpp
  prsls/multibody/piston_stops.cpp
  prsls/multibody/apparent_air.cpp
  prsls/multibody/line_coupling.cpp
  prsls/multibody/slider_equations.cpp
  prsls/multibody/direct_integrator.cpp
  prsls/multibody/simbody_engine.cpp
  prsls/engines/run_engine.cpp
  prsls/touchdown/impact_curve.cpp
  prsls/touchdown/activation_study.cpp
  prsls/touchdown/trigger.cpp
  prsls/compare/comparison.cpp
  prsls/validation/validation.cpp
  prsls/util/number_format.cpp
  prsls/environment/air_column.cpp
  prsls/environment/standard_atmosphere.cpp
  prsls/environment/wind.cpp
  prsls/util/atomic_file.cpp
  prsls/util/kept_results.cpp
  prsls/output/output_folder.cpp
  prsls/output/run_files.cpp
  prsls/output/comparison_files.cpp
  prsls/output/activation_files.cpp
  prsls/output/design_files.cpp
  prsls/output/cushion_files.cpp
  prsls/output/validation_files.cpp
  prsls/output/sweep_files.cpp
  prsls/output/run_table.cpp
  prsls/output/plots.cpp
  prsls/output/report.cpp
  prsls/sweep/sweep_plan.cpp
  prsls/sweep/case_study.cpp
  prsls/sweep/design.cpp
  prsls/sweep/field_chart.cpp
  prsls/sweep/cushion.cpp
  prsls/sweep/distributed.cpp
  prsls/sweep/sweep_csv.cpp
  prsls/sweep/sweep_statistics.cpp
  prsls/sweep/sweep_runner.cpp
)
# The library twice from the same objects: shared, the one programs and plugins link (symbols
# hidden but for the public headers' declarations: prsls/export.hpp), and static, for the tests,
# which exercise what the library keeps to itself. Compiling (prsls_objects) and linking
# (prsls_core, prsls_static) are set apart below.
set_target_properties(prsls_objects PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden
                                               VISIBILITY_INLINES_HIDDEN ON)
add_library(prsls_core SHARED $<TARGET_OBJECTS:prsls_objects>)
add_library(prsls_static STATIC $<TARGET_OBJECTS:prsls_objects>)
add_library(prsls::core ALIAS prsls_core)
set_target_properties(prsls_core PROPERTIES OUTPUT_NAME prsls EXPORT_NAME core VERSION ${PROJECT_VERSION}
                                            SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
set_target_properties(prsls_static PROPERTIES OUTPUT_NAME prsls_static)
target_link_options(prsls_core PRIVATE "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/package/exports.map")
set_property(TARGET prsls_core APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package/exports.map)

# The generated header, prsls/version.hpp, lives in the build tree beside nothing else.
set(PRSLS_GENERATED_INCLUDEDIR ${PROJECT_BINARY_DIR}/generated)
configure_file(package/version.hpp.in ${PRSLS_GENERATED_INCLUDEDIR}/prsls/version.hpp @ONLY)
set(PRSLS_INCLUDE_DIRS $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<BUILD_INTERFACE:${PRSLS_GENERATED_INCLUDEDIR}>)
target_include_directories(prsls_objects PUBLIC ${PRSLS_INCLUDE_DIRS})
target_include_directories(prsls_objects SYSTEM PRIVATE ${UDUNITS2_INCLUDE_DIR})
target_compile_options(prsls_objects PRIVATE ${PRSLS_WARNINGS})
# A shared library's exported functions may be replaced at load time (ELF interposition), so
# the compiler may neither inline nor call directly one of them from another: such calls go
# through the PLT. Nothing replaces ours, and the integrators' inner loops call public functions
# (the three-mass system's) at every stage; this lets them inline (the same arithmetic, the same bits).
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-fno-semantic-interposition PRSLS_HAS_NO_SEMANTIC_INTERPOSITION)
if(PRSLS_HAS_NO_SEMANTIC_INTERPOSITION)
  target_compile_options(prsls_objects PRIVATE -fno-semantic-interposition)
endif()
# Debian builds Simbody without NDEBUG, and some of its inline header code differs with it (its
# State's cache bookkeeping): objects compiled with NDEBUG against its headers crashed inside
# realizeTopology. So whatever the build type, the library's own code keeps asserts.
target_compile_options(prsls_objects PRIVATE -UNDEBUG)
# Where the bundled models and scenarios are, relative to the library itself (as installed, and
# in the build tree, which mirrors the installation).
file(RELATIVE_PATH PRSLS_DATA_FROM_LIBRARY ${CMAKE_INSTALL_FULL_LIBDIR} ${CMAKE_INSTALL_FULL_DATADIR}/prsls)
target_compile_definitions(prsls_objects PRIVATE PRSLS_DATA_FROM_LIBRARY="${PRSLS_DATA_FROM_LIBRARY}")
# PUBLIC: what the public headers include (Simbody in multibody/, yaml-cpp in sweep/, JSON in
# output/); PRIVATE: what only the sources use.
set(PRSLS_PUBLIC_DEPENDENCIES nlohmann_json::nlohmann_json yaml-cpp SimTKsimbody SimTKmath SimTKcommon)
set(PRSLS_PRIVATE_DEPENDENCIES Boost::boost ${UDUNITS2_LIBRARY} urdfdom::urdfdom_model Eigen3::Eigen ${CMAKE_DL_LIBS})
# MPI (Debian's OpenMPI) only where found: `mpirun -np N prsls sweep ...`.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  target_compile_definitions(prsls_objects PRIVATE PRSLS_WITH_MPI)
  list(APPEND PRSLS_PRIVATE_DEPENDENCIES MPI::MPI_CXX)
  message(STATUS "prsls: building with MPI (${MPI_CXX_LIBRARY_VERSION_STRING})")
else()
  message(STATUS "prsls: MPI not found; sweeps run on one machine")
endif()
target_link_libraries(prsls_objects PUBLIC ${PRSLS_PUBLIC_DEPENDENCIES} PRIVATE ${PRSLS_PRIVATE_DEPENDENCIES})
foreach(library prsls_core prsls_static)
  target_include_directories(${library} PUBLIC ${PRSLS_INCLUDE_DIRS} $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${library} PUBLIC ${PRSLS_PUBLIC_DEPENDENCIES} PRIVATE ${PRSLS_PRIVATE_DEPENDENCIES})
endforeach()

# prsls::plugin: for code that touches Simbody's State itself (a force element, a plugin): the
# library and the same rule. prsls::core alone does not impose it on its users.
add_library(prsls_plugin INTERFACE)
add_library(prsls::plugin ALIAS prsls_plugin)
set_target_properties(prsls_plugin PROPERTIES EXPORT_NAME plugin)
target_link_libraries(prsls_plugin INTERFACE prsls_core)
target_compile_options(prsls_plugin INTERFACE -UNDEBUG)
# The tests' library: all of it, static, with the same rule.
add_library(prsls_internal INTERFACE)
target_link_libraries(prsls_internal INTERFACE prsls_static)
target_compile_options(prsls_internal INTERFACE -UNDEBUG)

# The command line: its own target, thin over the library.
add_executable(prsls
  prsls/cli/main.cpp
  prsls/cli/options.cpp
  prsls/cli/run_command.cpp
  prsls/cli/compare_command.cpp
  prsls/cli/activation_command.cpp
  prsls/cli/plot_command.cpp
  prsls/cli/sweep_command.cpp
  prsls/cli/design_command.cpp
  prsls/cli/validate_command.cpp
  prsls/cli/chart_command.cpp
  prsls/cli/cushion_command.cpp
)
target_compile_options(prsls PRIVATE ${PRSLS_WARNINGS})
target_link_libraries(prsls PRIVATE prsls::plugin CLI11::CLI11)
file(RELATIVE_PATH PRSLS_LIBRARY_FROM_BINARY ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set_target_properties(prsls PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
                                       INSTALL_RPATH "$ORIGIN/${PRSLS_LIBRARY_FROM_BINARY}")

# Installation: the program, the library and its headers, a CMake package
# (find_package(prsls CONFIG) gives prsls::core), and the bundled data under share/prsls.
include(CMakePackageConfigHelpers)
install(TARGETS prsls_core prsls_plugin EXPORT prslsTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT Runtime NAMELINK_COMPONENT Development
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT Development)
install(TARGETS prsls EXPORT prslsTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT Runtime)
# The public headers: not the command line's, not what the library keeps to itself (detail/).
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/prsls DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT Development
        FILES_MATCHING PATTERN "*.hpp" PATTERN "cli" EXCLUDE PATTERN "detail" EXCLUDE)
install(FILES ${PRSLS_GENERATED_INCLUDEDIR}/prsls/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/prsls
        COMPONENT Development)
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
                              INSTALL_DESTINATION ${PRSLS_CMAKE_DIR} PATH_VARS PRSLS_INSTALL_DATADIR PRSLS_PYTHON_INSTALL_DIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/prslsConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/prslsConfig.cmake ${PROJECT_BINARY_DIR}/prslsConfigVersion.cmake
        DESTINATION ${PRSLS_CMAKE_DIR} COMPONENT Development)
