# End-to-end tests of the web apps: node scripts that start `mvtrack <app> --port 0`, drive
# Debian's Chromium headless through playwright-core (tests/e2e/node_modules, from `npm ci`
# in scripts/setup.sh) and check the files and numbers. A script exits 77 (skipped) when
# Chromium or playwright-core is missing. They run against whichever mvtrack this build makes,
# the ASan build of .ci/run included (the browser is a separate, unsanitized process).
find_program(MVTRACK_NODE NAMES node nodejs)
if(NOT MVTRACK_NODE)
  message(STATUS "e2e tests: node not found, not registered (scripts/setup.sh installs nodejs)")
  return()
endif()

function(mvtrack_add_e2e_test name script)
  add_test(NAME e2e.${name}
    COMMAND ${MVTRACK_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/${script}
      --mvtrack $<TARGET_FILE:mvtrack> --source ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/${name}
      ${ARGN})
  # One browser at a time: Chromium is heavy on a 2-core CI machine.
  set_tests_properties(e2e.${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 RESOURCE_LOCK chromium LABELS e2e)
endfunction()

mvtrack_add_e2e_test(annotate annotate.test.mjs)
mvtrack_add_e2e_test(viewer viewer.test.mjs)
mvtrack_add_e2e_test(cross_origin cross_origin.test.mjs)  # other origins and rebound names cannot use a server
