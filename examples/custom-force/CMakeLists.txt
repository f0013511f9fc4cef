# A force element built outside prsls's source tree, against the installed package: a plugin
# library the installed program loads, and a program that uses prsls as a library.
#   cmake -S examples/custom-force -B build-example -DCMAKE_PREFIX_PATH=<prsls prefix>
#   cmake --build build-example && ctest --test-dir build-example
#   prsls --plugin build-example/libpayload_drag.so run examples/custom-force/tustin-payload-drag.yaml
cmake_minimum_required(VERSION 3.16)
project(prsls_custom_force LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)  # Simbody 3.7's headers reject C++20
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(prsls 0.3 CONFIG REQUIRED)

# The element: payload_drag.hpp and payload_drag.cpp.
add_library(payload_drag MODULE payload_drag.cpp)
target_link_libraries(payload_drag PRIVATE prsls::plugin)

# prsls as a library: load the plugin, run, check the drag's physics.
add_executable(payload_drag_drop main.cpp)
target_link_libraries(payload_drag_drop PRIVATE prsls::core)

enable_testing()
# The drag's work is the integral of its power over the history, and the energy ledger closes
# with the new channel in it.
add_test(NAME payload_drag_ledger_closes
         COMMAND payload_drag_drop $<TARGET_FILE:payload_drag> ${CMAKE_CURRENT_SOURCE_DIR}/tustin-payload-drag.yaml --check)
# The installed program runs the scenario with the plugin, and its history has the drag's column.
add_test(NAME payload_drag_runs_in_the_installed_prsls
         COMMAND prsls::prsls run ${CMAKE_CURRENT_SOURCE_DIR}/tustin-payload-drag.yaml
                 --plugin $<TARGET_FILE:payload_drag> --out ${CMAKE_CURRENT_BINARY_DIR}/drag-run)
set_tests_properties(payload_drag_runs_in_the_installed_prsls PROPERTIES FIXTURES_SETUP drag_run)
add_test(NAME payload_drag_column_is_in_the_history
         COMMAND ${CMAKE_COMMAND} -DHISTORY=${CMAKE_CURRENT_BINARY_DIR}/drag-run/history.csv -DCOLUMN=payload_drag_work_inlbf
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/has_column.cmake)
set_tests_properties(payload_drag_column_is_in_the_history PROPERTIES FIXTURES_REQUIRED drag_run)
