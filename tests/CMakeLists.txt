find_package(GTest REQUIRED)
find_package(ZLIB REQUIRED)  # the tests read PNG pictures back
include(GoogleTest)

add_executable(prsls_tests
  test_units.cpp
  test_scenario_loader.cpp
  test_gas_law.cpp
  test_three_mass_dynamics.cpp
  test_analytic_engine.cpp
  test_cli.cpp
  test_dense_output.cpp
  test_radau_iia.cpp
  test_model_loader.cpp
  test_simbody_engine.cpp
  test_extension_bodies.cpp
  test_retractor_friction.cpp
  test_walkthrough.cpp
  test_touchdown.cpp
  test_plots_and_report.cpp
  test_reliability.cpp
  test_sweep.cpp
  test_validation.cpp
  test_design_space.cpp
  test_data_safety.cpp
  test_sweep_statistics.cpp
  test_hostile_input.cpp
  test_trustworthy_answers.cpp
  test_plugins.cpp
  test_any_model.cpp
  test_drop_zone.cpp
  test_trigger.cpp
  test_landing.cpp
  test_field_chart.cpp
  test_wind.cpp
  test_direct_solver.cpp
)
target_compile_options(prsls_tests PRIVATE ${PRSLS_WARNINGS})
target_compile_definitions(prsls_tests PRIVATE PRSLS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PRSLS_BINARY="$<TARGET_FILE:prsls>"
                                               PRSLS_SHARED_LIBRARY="$<TARGET_FILE:prsls_core>")
# Libraries the plugin tests load into the program: one that provides a force type, one built
# for another ABI, one that is no plugin.
foreach(plugin constant_lift wrong_abi no_entry_point)
  add_library(test_plugin_${plugin} MODULE plugins/${plugin}.cpp)
  target_link_libraries(test_plugin_${plugin} PRIVATE prsls::plugin)
  target_compile_options(test_plugin_${plugin} PRIVATE ${PRSLS_WARNINGS})
  target_compile_definitions(prsls_tests PRIVATE PRSLS_TEST_PLUGIN_${plugin}="$<TARGET_FILE:test_plugin_${plugin}>")
  add_dependencies(prsls_tests test_plugin_${plugin})
endforeach()
add_dependencies(prsls_tests prsls)
# The library and GoogleTest only: the command line is tested as a user runs it, as a program.
target_link_libraries(prsls_tests PRIVATE prsls_internal GTest::gtest_main ZLIB::ZLIB Eigen3::Eigen)
# A bound on every test, so that a run that never ends fails instead of holding CI.
gtest_discover_tests(prsls_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

if(PRSLS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(prsls_benchmarks benchmarks/bench_engines.cpp)
  target_compile_options(prsls_benchmarks PRIVATE ${PRSLS_WARNINGS})
  target_compile_definitions(prsls_benchmarks PRIVATE PRSLS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(prsls_benchmarks PRIVATE prsls_internal benchmark::benchmark)
endif()

# libFuzzer targets (clang only): cmake -DCMAKE_CXX_COMPILER=clang++ -DPRSLS_FUZZ=ON
if(PRSLS_FUZZ)
  foreach(target fuzz_scenario fuzz_model fuzz_sweep fuzz_reference)
    add_executable(${target} fuzz/${target}.cpp)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    target_compile_definitions(${target} PRIVATE PRSLS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_link_libraries(${target} PRIVATE prsls_internal)
  endforeach()
endif()

# The Python module's tests (pytest), where the module is built: its results against the
# program's files; and the Python example, headless.
if(PRSLS_PYTHON_PATH)
  set(python_environment "PYTHONPATH=${PRSLS_PYTHON_PATH}" "PRSLS_BINARY=$<TARGET_FILE:prsls>"
                         "PRSLS_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "PRSLS_TEST_PLUGIN=$<TARGET_FILE:test_plugin_constant_lift>"
                         "MPLBACKEND=Agg")
  add_test(NAME python.module
           COMMAND ${PRSLS_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  add_test(NAME python.example
           COMMAND ${PRSLS_PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/impact_and_monte_carlo.py
                   --out ${CMAKE_CURRENT_BINARY_DIR}/python-example)
  set_tests_properties(python.module python.example PROPERTIES ENVIRONMENT "${python_environment}" TIMEOUT 600)
endif()
