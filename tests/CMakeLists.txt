include(GoogleTest)
find_package(GTest REQUIRED)

add_library(granfd_test_support STATIC formats/synthetic.cpp simulate/observables.cpp)
target_link_libraries(granfd_test_support PUBLIC granfd::formats GTest::gtest granfd_warnings ${HDF5_C_LIBRARIES})
target_include_directories(granfd_test_support SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})

# Foreign trajectory files (LAMMPS, pyh5md, ASE, MDTraj), kept in the repository: the suite needs
# nothing beside the clone.
set(GRANFD_SAMPLES ${CMAKE_SOURCE_DIR}/tests/data/samples)

function(granfd_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE granfd_test_support GTest::gtest_main granfd_warnings)
  target_compile_definitions(${name} PRIVATE GRANFD_SAMPLES="${GRANFD_SAMPLES}"
                             GRANFD_BINARY="$<TARGET_FILE:granfd>" GRANFD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

granfd_test(test_formats unit
  formats/test_kill.cpp
  formats/test_h5md_roundtrip.cpp
  formats/test_samples.cpp
  formats/test_bad_input.cpp
  formats/test_text_importers.cpp
  core/test_peculiar_temperature.cpp)

granfd_test(test_cli cli
  cli/run.cpp
  cli/test_cli_formats.cpp
  cli/test_cli_simulate_analyze.cpp
  cli/test_cli_trust.cpp
  cli/test_cli_hostile.cpp
  cli/test_mutations.cpp
  cli/test_cli_measure.cpp
  cli/test_cli_export.cpp
  cli/test_cli_merge.cpp
  cli/test_cli_protocol.cpp)
target_link_libraries(test_cli PRIVATE nlohmann_json::nlohmann_json granfd::analyze)  # JSON parsed; partials damaged  # the JSON documents, parsed
add_dependencies(test_cli granfd)

# The install rules: granfd installed under a fresh prefix runs from there.
add_test(NAME install_runs_from_its_prefix
         COMMAND bash -c "prefix=$(mktemp -d) && ${CMAKE_COMMAND} --install ${CMAKE_BINARY_DIR} --prefix $prefix >/dev/null && $prefix/bin/granfd --version && test -f $prefix/share/doc/granfd/README.md && test -f $prefix/share/doc/granfd/LICENSE && rm -rf $prefix")
set_tests_properties(install_runs_from_its_prefix PROPERTIES LABELS cli)
# The CMake package: a small program configured and built against the installed tree
# (find_package(granfd)), then run; a sanitized tree needs a sanitized consumer.
set(GRANFD_CONSUMER_FLAGS "")
if(GRANFD_SANITIZE)
  set(GRANFD_CONSUMER_FLAGS "-DCMAKE_CXX_FLAGS=-fsanitize=address,undefined -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined")
endif()
add_test(NAME installed_package_builds_a_consumer
         COMMAND bash -c "set -e; prefix=$(mktemp -d); trap 'rm -rf $prefix' EXIT; ${CMAKE_COMMAND} --install ${CMAKE_BINARY_DIR} --prefix $prefix >/dev/null; ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/consumer -B $prefix/consumer-build -DCMAKE_PREFIX_PATH=$prefix -DCMAKE_BUILD_TYPE=Release ${GRANFD_CONSUMER_FLAGS} >/dev/null; ${CMAKE_COMMAND} --build $prefix/consumer-build >/dev/null; $prefix/consumer-build/consumer $prefix/consumer.h5")
set_tests_properties(installed_package_builds_a_consumer PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION "consumer ok: T_A = ")

# The readers users already run: Debian's MDAnalysis and h5py open a granfd file (tests/python/).
# Debian's python3 (its packages live there), whatever python3 comes first on PATH.
find_program(GRANFD_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(GRANFD_SYSTEM_PYTHON)
  add_test(NAME mdanalysis_and_h5py_open_a_granfd_file
           COMMAND ${GRANFD_SYSTEM_PYTHON} -W ignore ${CMAKE_CURRENT_SOURCE_DIR}/python/open_with_mdanalysis.py
                   $<TARGET_FILE:granfd> ${CMAKE_BINARY_DIR}/python-tests)
  set_tests_properties(mdanalysis_and_h5py_open_a_granfd_file PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
  # A 2-D run's exports in MDAnalysis (H5MD, LAMMPSDUMP), ASE (extxyz) and LAMMPS (read_dump), and a
  # 2-D run stored in a 3-D file analysed in 2-D.
  add_test(NAME exports_open_in_mdanalysis_ase_and_lammps
           COMMAND ${GRANFD_SYSTEM_PYTHON} -W ignore ${CMAKE_CURRENT_SOURCE_DIR}/python/exports_open_in_their_tools.py
                   $<TARGET_FILE:granfd> ${CMAKE_BINARY_DIR}/python-exports)
  set_tests_properties(exports_open_in_mdanalysis_ase_and_lammps PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
  # External links, virtual datasets, external raw storage and hard-link cycles refused (h5py makes them).
  add_test(NAME files_that_point_elsewhere_are_refused
           COMMAND ${GRANFD_SYSTEM_PYTHON} -W ignore ${CMAKE_CURRENT_SOURCE_DIR}/python/files_that_point_elsewhere.py
                   $<TARGET_FILE:granfd> ${CMAKE_BINARY_DIR}/python-elsewhere)
  set_tests_properties(files_that_point_elsewhere_are_refused PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
  # granfd's own layout by its schema_version: 3 written, 2 and 1 read alike, a newer refused.
  add_test(NAME schema_versions_are_read_by_version
           COMMAND ${GRANFD_SYSTEM_PYTHON} -W ignore ${CMAKE_CURRENT_SOURCE_DIR}/python/schema_versions.py
                   $<TARGET_FILE:granfd> ${CMAKE_BINARY_DIR}/python-schema)
  set_tests_properties(schema_versions_are_read_by_version PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
  # Damaged partials (lying counts, NaN times or curves, out-of-range options) refused by merge.
  add_test(NAME damaged_partials_are_refused
           COMMAND ${GRANFD_SYSTEM_PYTHON} -W ignore ${CMAKE_CURRENT_SOURCE_DIR}/python/damaged_partials.py
                   $<TARGET_FILE:granfd> ${CMAKE_BINARY_DIR}/python-partials)
  set_tests_properties(damaged_partials_are_refused PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
  # The Python module against the command line (pytest; built with GRANFD_PYTHON).
  if(TARGET _granfd)
    add_test(NAME python_api_equals_the_command_line
             COMMAND ${GRANFD_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_python_api.py
                     ${CMAKE_SOURCE_DIR}/examples/python/quickstart.py)
    set_tests_properties(python_api_equals_the_command_line PROPERTIES LABELS cli
                         ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GRANFD_BINARY=$<TARGET_FILE:granfd>;GRANFD_SAMPLES=${GRANFD_SAMPLES};MPLBACKEND=Agg")
    # `import granfd` from an installed prefix's site-packages, the plots included.
    add_test(NAME python_module_imports_from_its_prefix
             COMMAND bash -c "set -e; prefix=$(mktemp -d); trap 'rm -rf $prefix' EXIT; ${CMAKE_COMMAND} --install ${CMAKE_BINARY_DIR} --prefix $prefix >/dev/null; cd $prefix; PYTHONPATH=$prefix/lib/python3/dist-packages MPLBACKEND=Agg ${GRANFD_SYSTEM_PYTHON} -c 'import granfd, granfd.plot; assert granfd.__file__.startswith(\"'$prefix'\"); print(len(granfd.analyses()))'")
    set_tests_properties(python_module_imports_from_its_prefix PROPERTIES LABELS cli)
  endif()
  # Sizes that lie (deflated extents, atom counts, scenes, --max-memory) refused before allocating.
  add_test(NAME sizes_that_lie_are_refused
           COMMAND ${GRANFD_SYSTEM_PYTHON} -W ignore ${CMAKE_CURRENT_SOURCE_DIR}/python/sizes_that_lie.py
                   $<TARGET_FILE:granfd> ${CMAKE_BINARY_DIR}/python-sizes)
  set_tests_properties(sizes_that_lie_are_refused PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
  # A real LAMMPS run with fix addforce, analysed through its protocol (examples/lammps-drag).
  add_test(NAME lammps_run_with_a_protocol
           COMMAND ${GRANFD_SYSTEM_PYTHON} -W ignore ${CMAKE_CURRENT_SOURCE_DIR}/python/lammps_run_with_a_protocol.py
                   $<TARGET_FILE:granfd> ${CMAKE_SOURCE_DIR}/examples/lammps-drag ${CMAKE_BINARY_DIR}/lammps-drag)
  set_tests_properties(lammps_run_with_a_protocol PROPERTIES LABELS validation SKIP_RETURN_CODE 77)
  # The README's quickstart blocks are what the code prints (scripts/regenerate-docs rewrites them).
  add_test(NAME docs_quickstart_block_matches
           COMMAND ${GRANFD_SYSTEM_PYTHON} ${CMAKE_SOURCE_DIR}/scripts/regenerate-docs --check --granfd $<TARGET_FILE:granfd>)
  set_tests_properties(docs_quickstart_block_matches PROPERTIES LABELS cli)
  # Every panel of the paper at low precision (a few minutes): only with -DGRANFD_REPRODUCE_TEST=ON,
  # then `ctest -L optional`; never in the default run.
  if(GRANFD_REPRODUCE_TEST)
    add_test(NAME reproduce_quick
             COMMAND ${GRANFD_SYSTEM_PYTHON} ${CMAKE_SOURCE_DIR}/scripts/reproduce --quick --no-docs
                     --out ${CMAKE_BINARY_DIR}/reproduce-quick --granfd $<TARGET_FILE:granfd>)
    set_tests_properties(reproduce_quick PROPERTIES LABELS optional TIMEOUT 900)
  endif()
endif()

if(GRANFD_MPI)
  add_test(NAME mpi_simulate_and_analyze_over_ranks
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/simulate_and_analyze_over_ranks.sh $<TARGET_FILE:granfd>
                   ${MPIEXEC_EXECUTABLE} ${CMAKE_BINARY_DIR}/mpi-simulate)
  set_tests_properties(mpi_simulate_and_analyze_over_ranks PROPERTIES LABELS cli TIMEOUT 300)
  if(GRANFD_SANITIZE)
    # Open MPI does not free all it allocates, in components whose frames have no names to
    # suppress: under the sanitizers this test checks memory errors, not leaks (every other test
    # checks leaks too).
    set_tests_properties(mpi_simulate_and_analyze_over_ranks PROPERTIES
                         ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:allocator_may_return_null=1")
  endif()
endif()

# Every link and repository path named in README.md, docs/ and the examples' READMEs resolves.
find_program(GRANFD_PYTHON3 python3 REQUIRED)
add_test(NAME docs_links_resolve COMMAND ${GRANFD_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/docs_links.py ${CMAKE_SOURCE_DIR})
set_tests_properties(docs_links_resolve PROPERTIES LABELS unit)
add_test(NAME dependency_rule COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dependency_rule.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(dependency_rule PROPERTIES LABELS unit)
add_test(NAME include_graph COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/include_graph.sh ${CMAKE_SOURCE_DIR}
                                    ${CMAKE_CXX_COMPILER})
set_tests_properties(include_graph PROPERTIES LABELS unit)

granfd_test(test_simulate unit
  simulate/test_cell_grid.cpp
  simulate/test_collision.cpp
  simulate/test_event_tree.cpp
  simulate/test_pair_timing.cpp
  simulate/test_random.cpp
  simulate/test_scene.cpp)
target_link_libraries(test_simulate PRIVATE granfd::simulate)

granfd_test(test_simulate_validation validation
  simulate/test_dsmc_validation.cpp
  simulate/test_test_particles.cpp)
target_link_libraries(test_simulate_validation PRIVATE granfd::simulate)

granfd_test(test_analyze unit
  analyze/test_correlator.cpp
  analyze/test_kinetic_theory.cpp
  analyze/test_trust.cpp
  analyze/test_coverage.cpp
  analyze/test_mode_sum.cpp)
target_link_libraries(test_analyze PRIVATE granfd::analyze)

granfd_test(test_analyze_validation validation
  analyze/test_analysis_validation.cpp
  analyze/test_velocity_autocorrelation.cpp
  analyze/test_current_spectra.cpp
  analyze/test_zero_field_mobility.cpp)
target_link_libraries(test_analyze_validation PRIVATE granfd::analyze granfd::simulate)

granfd_test(test_edmd_validation validation
  simulate/test_edmd_validation.cpp)
target_link_libraries(test_edmd_validation PRIVATE granfd::simulate)

# One suite every engine passes (tests/simulate/test_conformance.cpp).
granfd_test(test_conformance validation
  simulate/test_conformance.cpp)
target_link_libraries(test_conformance PRIVATE granfd::simulate)
