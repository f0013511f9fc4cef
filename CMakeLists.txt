cmake_minimum_required(VERSION 3.25)
project(prsls VERSION 0.1.0 LANGUAGES CXX)

# Simbody 3.7's headers do not compile as C++20.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Debian builds Simbody without NDEBUG, and some of its inline header code differs with it
# (its State's cache bookkeeping): objects of ours compiled with NDEBUG crashed inside
# realizeTopology. So Release here is optimised but keeps asserts.
set(CMAKE_CXX_FLAGS_RELEASE "-O2" CACHE STRING "Release flags (no NDEBUG, see above)" FORCE)

option(PRSLS_WERROR "Treat warnings as errors" ON)
option(PRSLS_BUILD_TESTS "Build the unit tests" ON)
option(PRSLS_BUILD_BENCHMARKS "Build the Google Benchmarks" ON)
option(PRSLS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PRSLS_FUZZ "Build the libFuzzer targets (clang)" OFF)

set(PRSLS_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(PRSLS_WERROR)
  list(APPEND PRSLS_WARNINGS -Werror)
endif()
if(PRSLS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(PRSLS_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# All dependencies come from Debian packages (see README, "Dependencies").
find_package(yaml-cpp REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json 3.10 REQUIRED CONFIG)
find_package(Simbody 3.7 REQUIRED CONFIG)
find_package(urdfdom REQUIRED CONFIG)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)  # header-only: Odeint
find_path(UDUNITS2_INCLUDE_DIR udunits2.h REQUIRED)
find_library(UDUNITS2_LIBRARY udunits2 REQUIRED)

add_subdirectory(src)

if(PRSLS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
