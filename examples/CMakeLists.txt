# Benchmarks and examples (not part of the default test run: label "bench").
#
# Each benchmark is a build target and a ctest test labelled "bench"
# (`ctest -L bench` runs them all; the suite runs `ctest -LE bench`). Each
# prints its results and writes them to ${CMAKE_BINARY_DIR}/bench/*.txt.
# The default runs take a few minutes in all; full-size runs:
# CSPH_BENCH_FULL=1 in the environment (the spherical Noh at h = 0.7), or
# the programs' options (examples/bench/README.md).
set(CSPH_BENCH_DIR ${CMAKE_BINARY_DIR}/bench)
set(CSPH_BENCH_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_WAIT_POLICY=PASSIVE")

foreach(name bench_pairs bench_scaling bench_memory bench_snapshot bench_passes)
  add_executable(${name} bench/${name}.cpp)
  target_link_libraries(${name} PRIVATE csph_core)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CSPH_BENCH_DIR})
endforeach()

# Pair cost, rz against planar2d on the same lattice block (~1 minute).
add_test(NAME bench_pairs COMMAND bench_pairs --out ${CSPH_BENCH_DIR}/pair_cost.txt)
# Time per particle per evaluation, 1e3 .. 1e6 particles (~1 minute).
add_test(NAME bench_scaling COMMAND bench_scaling --out ${CSPH_BENCH_DIR}/scaling.txt)
# Peak RSS per particle at 1e6 particles, in-process (~20 s) and of the real program (~1 minute).
add_test(NAME bench_memory COMMAND bench_memory --out ${CSPH_BENCH_DIR}/memory.txt)
add_test(NAME bench_memory_csph COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bench/memory_csph.sh $<TARGET_FILE:csph> ${CSPH_BENCH_DIR})
# (bench_snapshot FILE.h5 and bench_passes FILE.h5: the cost on a saved state,
# e.g. a late-time Noh snapshot; tools, not tests: they need an output file.)
# Spherical Noh on 1 and 2 threads (h = 1.4: ~2 minutes; CSPH_BENCH_FULL=1: h = 0.7).
add_test(NAME bench_noh_spherical COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bench/noh_spherical.sh $<TARGET_FILE:csph> ${CSPH_BENCH_DIR})
set_tests_properties(bench_pairs bench_scaling bench_memory bench_memory_csph bench_noh_spherical
                     PROPERTIES LABELS bench TIMEOUT 3600 ENVIRONMENT "${CSPH_BENCH_ENV}")

# The same as build targets: `cmake --build build --target bench` runs them all.
add_custom_target(bench_noh_spherical
  COMMAND ${CMAKE_COMMAND} -E env ${CSPH_BENCH_ENV} ${CMAKE_CURRENT_SOURCE_DIR}/bench/noh_spherical.sh $<TARGET_FILE:csph> ${CSPH_BENCH_DIR}
  DEPENDS csph USES_TERMINAL)
add_custom_target(bench_memory_csph
  COMMAND ${CMAKE_COMMAND} -E env ${CSPH_BENCH_ENV} ${CMAKE_CURRENT_SOURCE_DIR}/bench/memory_csph.sh $<TARGET_FILE:csph> ${CSPH_BENCH_DIR}
  DEPENDS csph USES_TERMINAL)
add_custom_target(bench
  COMMAND ${CMAKE_CTEST_COMMAND} -L bench --output-on-failure
  WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
  DEPENDS csph bench_pairs bench_scaling bench_memory bench_snapshot bench_passes USES_TERMINAL)
