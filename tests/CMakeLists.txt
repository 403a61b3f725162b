# Catch2 (v2) tests, registered with ctest. Every tests/test_*.cpp joins the one
# test binary; each TEST_CASE becomes a ctest entry.
find_package(Catch2 2 REQUIRED)
include(Catch)
file(GLOB DCA_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(dca_tests main.cpp ${DCA_TEST_SOURCES})
target_include_directories(dca_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(dca_tests PRIVATE dca_studies dca_scene_io Catch2::Catch2)
target_compile_definitions(dca_tests PRIVATE DCA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Test cases tagged [long] (the physics validations, 6 to 24 s each here with
# one thread) get the ctest label "long": scripts/test.sh --quick leaves them
# out, as does scripts/sanitize.sh (tests/sanitizer_skip.txt).
catch_discover_tests(dca_tests TEST_SPEC "~[long]" WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
catch_discover_tests(dca_tests TEST_SPEC "[long]" WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
                     PROPERTIES LABELS long)

# dca bench: the --json rows carry the documented keys; bad options are refused.
add_test(NAME "CLI: dca bench --json gives rows with the documented keys"
         COMMAND dca bench --scene droplet --sizes 1000 --threads-list 1 --repeats 1
                 --min-time 0.01 --json -q)
set_tests_properties("CLI: dca bench --json gives rows with the documented keys" PROPERTIES
  PASS_REGULAR_EXPRESSION "\"bytes_per_particle\".*\"neighbours_mean\".*\"pair_evals_per_s\".*\"particle_steps_per_s\".*\"particles\".*\"scene\".*\"threads\"")
add_test(NAME "CLI: dca bench prices the contact-line forces on the friction tube"
         COMMAND dca bench --scene tube_friction --sizes 7000 --threads-list 1 --repeats 1
                 --min-time 0.01 --set forces.contact_line_pinning.theta_r=65 --json -q)
set_tests_properties("CLI: dca bench prices the contact-line forces on the friction tube" PROPERTIES
  PASS_REGULAR_EXPRESSION "\"contact_lines\".*\"scene\": \"tube_friction\".*\"set\": .*theta_r=65")
add_test(NAME "CLI: dca bench refuses an unknown precision"
         COMMAND dca bench --precision half -q)
set_tests_properties("CLI: dca bench refuses an unknown precision" PROPERTIES
  PASS_REGULAR_EXPRESSION "--precision: allowed double, float")

# dca study --plan predicts each run's steps and wall time, and the study's.
add_test(NAME "CLI: dca study --plan predicts the runs' cost"
         COMMAND dca study ${PROJECT_SOURCE_DIR}/studies/presets/tube_friction.json
                 --db cli_plan_cost.db --plan)
set_tests_properties("CLI: dca study --plan predicts the runs' cost" PROPERTIES
  PASS_REGULAR_EXPRESSION "pred steps.*predicted: (at most )?[0-9]+ s for the 12 run\\(s\\) to run")

# The hard-case stability suite, CI-sized (the full suite: dca selftest --hard,
# about 10 minutes here; docs/results/reliability.md).
add_test(NAME "Stability: dca selftest --hard --quick meets every expectation"
         COMMAND dca selftest --hard --quick -q --threads 1)

add_test(NAME "CLI: dca selftest names an unknown case and lists the known ones"
         COMMAND dca selftest --hard --case no_such_case -q)
set_tests_properties("CLI: dca selftest names an unknown case and lists the known ones" PROPERTIES
  PASS_REGULAR_EXPRESSION "--case: unknown case 'no_such_case'; known: tube_advancing")
add_test(NAME "CLI: a thread count out of range names the flag and the range"
         COMMAND dca run ${PROJECT_SOURCE_DIR}/scenes/free_droplet_quick.json --threads 5000)
set_tests_properties("CLI: a thread count out of range names the flag and the range" PROPERTIES
  PASS_REGULAR_EXPRESSION "--threads: Value 5000 not in range 0 to 1024")

# The study tests start dca itself (a killed study, two processes on one store).
add_dependencies(dca_tests dca)
target_compile_definitions(dca_tests PRIVATE DCA_EXE="$<TARGET_FILE:dca>")

# dca study and dca export: bad input is named, with the allowed values.
add_test(NAME "CLI: dca study names an unknown spec key with its JSON path"
         COMMAND dca study ${PROJECT_SOURCE_DIR}/tests/data/bad_study.json --plan -q
                 --db ${CMAKE_CURRENT_BINARY_DIR}/cli_bad_study.db)
set_tests_properties("CLI: dca study names an unknown spec key with its JSON path" PROPERTIES
  PASS_REGULAR_EXPRESSION "/vary/0/parm: unknown key 'parm' \\(did you mean 'param'\\?\\)")
add_test(NAME "CLI: dca export refuses a store that does not exist"
         COMMAND dca export --db ${CMAKE_CURRENT_BINARY_DIR}/no_such_store.db)
set_tests_properties("CLI: dca export refuses a store that does not exist" PROPERTIES
  PASS_REGULAR_EXPRESSION "--db: '.*no_such_store.db' does not exist")
add_test(NAME "CLI: dca study --json reports planned, reused, ran, failed and wall_s"
         COMMAND dca study ${PROJECT_SOURCE_DIR}/tests/data/tiny_study.json --json -q
                 --db ${CMAKE_CURRENT_BINARY_DIR}/cli_tiny_study.db)
set_tests_properties("CLI: dca study --json reports planned, reused, ran, failed and wall_s"
  PROPERTIES PASS_REGULAR_EXPRESSION "\"failed\": 0.*\"planned\": 2.*\"ran\": [02].*\"reused\": [02].*\"wall_s\"")
add_test(NAME "CLI: dca export writes the samples of a study as CSV"
         COMMAND dca export --db ${CMAKE_CURRENT_BINARY_DIR}/cli_tiny_study.db --table samples
                 --format csv --study tiny)
set_tests_properties("CLI: dca export writes the samples of a study as CSV" PROPERTIES
  PASS_REGULAR_EXPRESSION "^run_id,seq,t,step,theta_left,theta_right,theta_mean,contact_left,contact_right,v_t,ca,gamma,radius,pressure_bulk,data_json\n[12],0,"
  DEPENDS "CLI: dca study --json reports planned, reused, ran, failed and wall_s")
add_test(NAME "CLI: dca export refuses an unknown table and lists the allowed ones"
         COMMAND dca export --db ${CMAKE_CURRENT_BINARY_DIR}/cli_tiny_study.db --table users)
set_tests_properties("CLI: dca export refuses an unknown table and lists the allowed ones"
  PROPERTIES PASS_REGULAR_EXPRESSION "allowed studies, runs, study_runs, samples, calibrations, fits"
  DEPENDS "CLI: dca study --json reports planned, reused, ran, failed and wall_s")

# dca correlations, dca invert and dca fit: keys and errors.
add_test(NAME "CLI: dca correlations --json gives ca, jiang, bracke, seebergh_berg, cox_voinov"
         COMMAND dca correlations --theta-s 69.53 --ca 1e-5:1e-1 --points 3 --json)
set_tests_properties("CLI: dca correlations --json gives ca, jiang, bracke, seebergh_berg, cox_voinov"
  PROPERTIES PASS_REGULAR_EXPRESSION "\"bracke\".*\"ca\": 1e-05.*\"cox_voinov\".*\"jiang\".*\"seebergh_berg\"")
add_test(NAME "CLI: dca invert names the line and column of a bad lab file"
         COMMAND dca invert --target ${PROJECT_SOURCE_DIR}/tests/data/bad_lab.csv
                 --db ${CMAKE_CURRENT_BINARY_DIR}/cli_tiny_study.db)
set_tests_properties("CLI: dca invert names the line and column of a bad lab file" PROPERTIES
  PASS_REGULAR_EXPRESSION "bad_lab.csv:3: column theta_d: 'not-a-number' is not a finite number"
  DEPENDS "CLI: dca study --json reports planned, reused, ran, failed and wall_s")
add_test(NAME "CLI: dca invert --refine needs the sweep to simulate"
         COMMAND dca invert --target ${PROJECT_SOURCE_DIR}/studies/examples/jiang_advancing.csv
                 --db ${CMAKE_CURRENT_BINARY_DIR}/cli_tiny_study.db --refine 2)
set_tests_properties("CLI: dca invert --refine needs the sweep to simulate" PROPERTIES
  PASS_REGULAR_EXPRESSION "--refine: needs --verify SPEC")
add_test(NAME "CLI: dca invert --refine names its allowed range"
         COMMAND dca invert --target ${PROJECT_SOURCE_DIR}/studies/examples/jiang_advancing.csv
                 --db ${CMAKE_CURRENT_BINARY_DIR}/cli_tiny_study.db --refine 50
                 --verify ${PROJECT_SOURCE_DIR}/studies/presets/fig6_quick.json)
set_tests_properties("CLI: dca invert --refine names its allowed range" PROPERTIES
  PASS_REGULAR_EXPRESSION "--refine: 50; allowed 0 .. 20")
add_test(NAME "CLI: dca invert names the levers --param allows"
         COMMAND dca invert --target ${PROJECT_SOURCE_DIR}/studies/examples/jiang_advancing.csv
                 --db ${CMAKE_CURRENT_BINARY_DIR}/cli_tiny_study.db --param zeta,slip)
set_tests_properties("CLI: dca invert names the levers --param allows" PROPERTIES
  PASS_REGULAR_EXPRESSION "--param: 'slip'; allowed eta_star, slip_length, zeta, theta_r, theta_a")
add_test(NAME "CLI: dca invert names the directions it allows"
         COMMAND dca invert --target ${PROJECT_SOURCE_DIR}/studies/examples/jiang_advancing.csv
                 --db ${CMAKE_CURRENT_BINARY_DIR}/cli_tiny_study.db --direction up)
set_tests_properties("CLI: dca invert names the directions it allows" PROPERTIES
  PASS_REGULAR_EXPRESSION "--direction: 'up'; allowed advancing, receding, both")
add_test(NAME "CLI: dca fit says when a store holds no tube runs"
         COMMAND dca fit --db ${CMAKE_CURRENT_BINARY_DIR}/cli_tiny_study.db)
set_tests_properties("CLI: dca fit says when a store holds no tube runs" PROPERTIES
  PASS_REGULAR_EXPRESSION "no capillary-tube runs with a theta_d"
  DEPENDS "CLI: dca study --json reports planned, reused, ran, failed and wall_s")

# dca report (reports/report.py): every figure from a small fake store and the
# empty-store messages; then the page of a real tiny store in headless
# Chromium (skipped, exit 77, where the set-up script could not install it).
add_test(NAME "Report: every figure from a small store, and clear messages for an empty one"
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/reports/test_report.py --dca $<TARGET_FILE:dca>)
add_test(NAME "Report: dca report's page renders in headless Chromium with every image loaded"
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/report_browser_test.sh $<TARGET_FILE:dca>
                 ${CMAKE_CURRENT_BINARY_DIR}/report_browser)
set_tests_properties("Report: dca report's page renders in headless Chromium with every image loaded"
  PROPERTIES SKIP_RETURN_CODE 77)

# The CI-sized sanitizer tests (scripts/sanitize.sh --ci, called by
# scripts/test.sh): the tests of what reads and stores users' input (scene,
# study and lab-CSV parsers, bad input, the SQLite store, the fits) and of the
# neighbour search, in a binary that does not link the engine, so that CI can
# afford its ASan + UBSan build beside the Release one. ctest label
# "sanitizer_ci". The whole suite under the sanitizers: scripts/sanitize.sh.
if(DCA_SANITIZE)
  add_executable(dca_sanitizer_tests main.cpp test_bad_input.cpp test_cell_list.cpp
                 test_database.cpp test_store.cpp test_linear_fit.cpp test_power_law.cpp
                 test_pair_laws.cpp ${PROJECT_SOURCE_DIR}/core/forces/pair_force.cpp)
  target_include_directories(dca_sanitizer_tests PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(dca_sanitizer_tests PRIVATE dca_study_plan dca_calibration dca_db
                        dca_scene_io Catch2::Catch2)
  target_compile_definitions(dca_sanitizer_tests PRIVATE DCA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  catch_discover_tests(dca_sanitizer_tests TEST_PREFIX "sanitizer: "
                       WORKING_DIRECTORY ${CMAKE_BINARY_DIR} PROPERTIES LABELS sanitizer_ci)
  # The engine and the study runner, briefly (tests/test_engine_sanitized.cpp):
  # every scene, force, probe and pair-loop precision for a few dozen steps.
  add_executable(dca_sanitizer_engine_tests main.cpp test_engine_sanitized.cpp)
  target_include_directories(dca_sanitizer_engine_tests PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(dca_sanitizer_engine_tests PRIVATE dca_studies dca_scene_io
                        Catch2::Catch2)
  target_compile_definitions(dca_sanitizer_engine_tests PRIVATE
                             DCA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  catch_discover_tests(dca_sanitizer_engine_tests TEST_PREFIX "sanitizer: "
                       WORKING_DIRECTORY ${CMAKE_BINARY_DIR} PROPERTIES LABELS sanitizer_ci)
endif()

# The Python module (cli/python) under pytest: its results against the CLI's.
if(TARGET _dca)
  add_test(NAME "Python: the dca module under pytest (tests/python)"
           COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_BINARY_DIR}/python
                   DCA_EXE=$<TARGET_FILE:dca> DCA_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                   PYTHONDONTWRITEBYTECODE=1
                   ${DCA_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${PROJECT_SOURCE_DIR}/tests/python
           WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  # Installed: the executable, find_package(dca) from examples/cpp, the module.
  add_test(NAME "Install: cmake --install, find_package(dca) from examples/cpp, the module"
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install_test.sh ${CMAKE_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR} ${DCA_PYTHON_EXECUTABLE})
  # The example notebook, executed headless with its outputs kept cleared; one
  # thread per run (dca would take both cores, beside another test: 329 s).
  add_test(NAME "Notebook: examples/calibrate_sweep_fit.ipynb executes headless"
           COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_BINARY_DIR}/python
                   DCA_SOURCE_DIR=${PROJECT_SOURCE_DIR} PYTHONDONTWRITEBYTECODE=1
                   DCA_NOTEBOOK_THREADS=1
                   ${DCA_PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/python/run_notebook.py
                   ${PROJECT_SOURCE_DIR}/examples/calibrate_sweep_fit.ipynb)
  # The longest tests here: started first, so that they do not run alone at the end.
  set_tests_properties("Python: the dca module under pytest (tests/python)"
    "Install: cmake --install, find_package(dca) from examples/cpp, the module"
    "Notebook: examples/calibrate_sweep_fit.ipynb executes headless" PROPERTIES COST 1000)
endif()

# Distributed studies: the MPI tests start mpirun (tests/test_mpi_study.cpp),
# where it can start two processes here (checked once at configure time: a
# container without the shared memory or host name Open MPI needs says so
# below instead of failing every MPI test).
if(MPI_C_FOUND AND MPIEXEC_EXECUTABLE)
  execute_process(COMMAND id -u OUTPUT_VARIABLE _dca_uid OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(_dca_root_flag "")
  if(_dca_uid STREQUAL "0")
    set(_dca_root_flag --allow-run-as-root)
  endif()
  execute_process(COMMAND ${MPIEXEC_EXECUTABLE} -n 2 --oversubscribe ${_dca_root_flag} true
                  RESULT_VARIABLE _dca_mpirun_rc OUTPUT_QUIET ERROR_VARIABLE _dca_mpirun_err
                  TIMEOUT 60)
  if(_dca_mpirun_rc EQUAL 0)
    target_compile_definitions(dca_tests PRIVATE DCA_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  else()
    message(WARNING "dca: MPI tests off: '${MPIEXEC_EXECUTABLE} -n 2 true' failed here "
                    "(${_dca_mpirun_rc}): ${_dca_mpirun_err}")
  endif()
endif()
# Under mpirun (here: its environment) a verb other than study is refused.
add_test(NAME "CLI: under mpirun only dca study runs; other verbs are refused"
         COMMAND ${CMAKE_COMMAND} -E env OMPI_COMM_WORLD_SIZE=3
                 $<TARGET_FILE:dca> run ${PROJECT_SOURCE_DIR}/scenes/free_droplet_quick.json)
set_tests_properties("CLI: under mpirun only dca study runs; other verbs are refused" PROPERTIES
  PASS_REGULAR_EXPRESSION "only 'dca study' runs distributed")

# The installed-tool conventions: dca --version without a verb, the bash
# completion and the man page generated from the verbs' own table.
add_test(NAME "CLI: dca --version, dca completion bash and dca man follow the installed-tool conventions"
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli_conventions_test.sh $<TARGET_FILE:dca>)
