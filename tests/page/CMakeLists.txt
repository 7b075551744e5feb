# The HTML plan page: its data read back (GoogleTest), and the page in headless Chromium.
sp_test(page_test
  SOURCES plan_page_test.cc
  DEPS core_render_page core_render core_mesh nlohmann_json::nlohmann_json)
add_dependencies(page_test setup-planner)
target_compile_definitions(page_test PRIVATE SP_CLI_PATH="$<TARGET_FILE:setup-planner>")
if(SP_HTML)
  target_compile_definitions(page_test PRIVATE SP_HAVE_THREE_JS)
endif()

# The browser test needs node, Chromium and web/node_modules (`scripts/install-deps.sh --browser`).
# It runs once, in the Release pass: a sanitizer build adds nothing to what a browser sees.
find_program(SP_NODE node)
set(SP_CHROMIUM /usr/bin/chromium CACHE FILEPATH "Chromium for the HTML page's browser test")
option(SP_REQUIRE_BROWSER_TEST "Fail to configure when the browser test cannot run (CI)" OFF)
set(missing "")
if(NOT SP_NODE)
  list(APPEND missing "node")
endif()
if(NOT EXISTS "${SP_CHROMIUM}")
  list(APPEND missing "${SP_CHROMIUM}")
endif()
if(NOT EXISTS "${PROJECT_SOURCE_DIR}/web/node_modules/playwright-core/package.json")
  list(APPEND missing "web/node_modules/playwright-core")
endif()
if(NOT SP_HTML)
  list(APPEND missing "the HTML page (SP_HTML=OFF)")
endif()
if(SP_SANITIZE OR SP_TSAN)
  message(STATUS "browser test: not in sanitizer builds")
elseif(missing)
  if(SP_REQUIRE_BROWSER_TEST)
    message(FATAL_ERROR "browser test: missing ${missing} (scripts/install-deps.sh --browser installs them)")
  endif()
  message(STATUS "browser test: not registered, missing ${missing} (scripts/install-deps.sh --browser)")
else()
  add_test(NAME plan_page_browser
    COMMAND ${SP_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/plan_page_browser_test.mjs
            --cli $<TARGET_FILE:setup-planner> --source ${PROJECT_SOURCE_DIR}
            --out ${CMAKE_CURRENT_BINARY_DIR}/browser --chromium ${SP_CHROMIUM}
            --screenshot ${CMAKE_CURRENT_BINARY_DIR}/browser/screenshot.png)
  set_tests_properties(plan_page_browser PROPERTIES LABELS browser TIMEOUT 300)
endif()
