# An extension of prsls built outside its source tree, against the installed package:
#   cmake -S examples/custom-force -B build-example -DCMAKE_PREFIX_PATH=<prsls prefix>
#   cmake --build build-example && ctest --test-dir build-example
cmake_minimum_required(VERSION 3.16)
project(prsls_custom_force LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)  # Simbody 3.7's headers reject C++20
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(prsls 0.2 CONFIG REQUIRED)

add_executable(payload_drag_drop main.cpp)
target_link_libraries(payload_drag_drop PRIVATE prsls::core)

enable_testing()
# Its own physics: the drag's work is the integral of its power over the history, and the
# energy ledger closes with the new channel in it.
add_test(NAME payload_drag_ledger_closes
         COMMAND payload_drag_drop ${CMAKE_CURRENT_SOURCE_DIR}/tustin-payload-drag.yaml --check)
