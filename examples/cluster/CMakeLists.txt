# A cluster of two canopies, in a URDF model and a scenario only: no code. Its tests run it in
# the installed prsls (found with its CMake package) and check the canopies' line loads.
#   cmake -S examples/cluster -B build-cluster -DCMAKE_PREFIX_PATH=<prsls prefix>
#   ctest --test-dir build-cluster
#   prsls run examples/cluster/tustin-cluster.yaml
cmake_minimum_required(VERSION 3.16)
project(prsls_cluster LANGUAGES CXX)  # the package's dependencies (Simbody) look for a compiler

find_package(prsls 0.3 CONFIG REQUIRED)
find_program(AWK awk REQUIRED)

enable_testing()
set(run ${CMAKE_CURRENT_BINARY_DIR}/cluster-run)
add_test(NAME cluster_runs_in_the_installed_prsls
         COMMAND prsls::prsls run ${CMAKE_CURRENT_SOURCE_DIR}/tustin-cluster.yaml --out ${run})
set_tests_properties(cluster_runs_in_the_installed_prsls PROPERTIES FIXTURES_SETUP cluster_run)
add_test(NAME cluster_canopy_loads_make_the_line_tension
         COMMAND ${AWK} -F, -f ${CMAKE_CURRENT_SOURCE_DIR}/check_loads.awk ${run}/history.csv)
set_tests_properties(cluster_canopy_loads_make_the_line_tension PROPERTIES FIXTURES_REQUIRED cluster_run)
# compare: the analytic engine flies the cluster's equivalent single canopy (the same drag
# area and air); the Simbody run is the cluster itself.
add_test(NAME cluster_compares_with_its_equivalent_canopy
         COMMAND prsls::prsls compare ${CMAKE_CURRENT_SOURCE_DIR}/tustin-cluster.yaml --out ${run}-compare)
