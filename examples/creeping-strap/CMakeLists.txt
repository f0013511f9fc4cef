# A force element with a state of its own and output columns, built outside prsls's source tree
# as a plugin library and run by the installed program:
#   cmake -S examples/creeping-strap -B build-strap -DCMAKE_PREFIX_PATH=<prsls prefix>
#   cmake --build build-strap && ctest --test-dir build-strap
#   prsls --plugin build-strap/libcreeping_strap.so run examples/creeping-strap/tustin-pod-strap.yaml
cmake_minimum_required(VERSION 3.16)
project(prsls_creeping_strap LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)  # Simbody 3.7's headers reject C++20
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(prsls 0.3 CONFIG REQUIRED)

# The element: two source files of its own, creeping_strap.hpp and creeping_strap.cpp.
add_library(creeping_strap MODULE creeping_strap.cpp)
target_link_libraries(creeping_strap PRIVATE prsls::plugin)

add_executable(check_strap_history check_strap_history.cpp)

enable_testing()
set(run ${CMAKE_CURRENT_BINARY_DIR}/strap-run)
add_test(NAME strap_runs_in_the_installed_prsls
         COMMAND prsls::prsls --plugin $<TARGET_FILE:creeping_strap> run ${CMAKE_CURRENT_SOURCE_DIR}/tustin-pod-strap.yaml
                 --out ${run})
set_tests_properties(strap_runs_in_the_installed_prsls PROPERTIES FIXTURES_SETUP strap_run)
# Its rest length, stretch and tension columns are in history.csv and obey its physics; its two
# ledger channels close the energy ledger.
add_test(NAME strap_history_obeys_its_physics COMMAND check_strap_history ${run}/history.csv 2000 4000)
set_tests_properties(strap_history_obeys_its_physics PROPERTIES FIXTURES_REQUIRED strap_run)
# PRSLS_PLUGIN_PATH loads it as --plugin does.
add_test(NAME strap_loads_from_the_plugin_path
         COMMAND prsls::prsls run ${CMAKE_CURRENT_SOURCE_DIR}/tustin-pod-strap.yaml --out ${run}-from-path)
set_tests_properties(strap_loads_from_the_plugin_path PROPERTIES ENVIRONMENT
                     "PRSLS_PLUGIN_PATH=$<TARGET_FILE_DIR:creeping_strap>")
# A data file never loads code: without the library, the model is refused, naming the type.
add_test(NAME strap_model_is_refused_without_its_library
         COMMAND prsls::prsls run ${CMAKE_CURRENT_SOURCE_DIR}/tustin-pod-strap.yaml --out ${run}-refused)
set_tests_properties(strap_model_is_refused_without_its_library PROPERTIES
                     PASS_REGULAR_EXPRESSION "prsls:force 'creeping_strap'.*unknown force type")
