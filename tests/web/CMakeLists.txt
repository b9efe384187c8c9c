# The web editor (integrations/web): build, unit tests (vitest), browser test (playwright-core driving
# Debian's chromium on SwiftShader against `lcsn serve`). Label `web`. A missing Node.js, node_modules
# or chromium is a failure with a message saying what to install, never a skip.
set(LCSN_WEB_SRC ${PROJECT_SOURCE_DIR}/integrations/web)
find_program(LCSN_NODE node)
find_program(LCSN_NPM npm)

if(NOT LCSN_NODE OR NOT LCSN_NPM)
  add_test(NAME web.toolchain
    COMMAND sh -c "echo 'web tests: node and npm are missing (Debian package nodejs; scripts/setup.sh installs it)'; exit 1")
  set_tests_properties(web.toolchain PROPERTIES LABELS web)
  return()
endif()

# Every step first checks the installed packages, so that a missing `npm ci` reads as such.
set(LCSN_WEB_NEED_MODULES
  "test -d node_modules/vite -a -d node_modules/three -a -d node_modules/playwright-core || { echo 'web tests: integrations/web/node_modules is missing or incomplete: run npm ci in integrations/web (scripts/setup.sh does)'; exit 1; }")

# 1. Build into the build tree (the same folder `lcsn serve` serves by default), never the source tree.
add_test(NAME web.build
  COMMAND ${LCSN_HERMETIC} sh -c "${LCSN_WEB_NEED_MODULES} && ${LCSN_NPM} run build --silent -- --outDir '${LCSN_WEB_DIST_DIR}' --emptyOutDir --logLevel warn"
  WORKING_DIRECTORY ${LCSN_WEB_SRC})
set_tests_properties(web.build PROPERTIES LABELS web FIXTURES_SETUP lcsn_web_dist TIMEOUT 120)

# 2. Unit tests of the pure JS modules.
add_test(NAME web.vitest
  COMMAND ${LCSN_HERMETIC} sh -c "${LCSN_WEB_NEED_MODULES} && ${LCSN_NPM} test --silent"
  WORKING_DIRECTORY ${LCSN_WEB_SRC})
set_tests_properties(web.vitest PROPERTIES LABELS web TIMEOUT 60)

# 3. The browser test (test/e2e.mjs says what it checks); its screenshots and the CPU renders it
#    compares them with go to the build tree.
add_test(NAME web.e2e
  COMMAND ${LCSN_HERMETIC} sh -c "${LCSN_WEB_NEED_MODULES} && exec '${LCSN_NODE}' test/e2e.mjs --lcsn '$<TARGET_FILE:lcsn>' --dist '${LCSN_WEB_DIST_DIR}' --out '${CMAKE_CURRENT_BINARY_DIR}/e2e'"
  WORKING_DIRECTORY ${LCSN_WEB_SRC})
set_tests_properties(web.e2e PROPERTIES LABELS web FIXTURES_REQUIRED lcsn_web_dist TIMEOUT 300
  RESOURCE_LOCK lcsn_web_browser)
