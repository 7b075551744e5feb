# The self-contained HTML page of a plan (plan_page.h): the page's own template and script, and
# three.js from the npm registry (web/package-lock.json pins it; `npm ci --prefix web` installs it),
# all embedded into the library at build time, so generating a page needs neither node nor a network.
# Without three.js the library still builds and PlanPageHtml returns FailedPrecondition.
set(SP_THREE_JS "${PROJECT_SOURCE_DIR}/web/node_modules/three/build/three.cjs" CACHE FILEPATH
    "three.js (CommonJS build) embedded into the HTML plan page")
option(SP_REQUIRE_THREE_JS "Fail to configure when SP_THREE_JS is missing (CI)" OFF)

set(three_input "")
if(EXISTS "${SP_THREE_JS}")
  set(three_input "${SP_THREE_JS}")
  message(STATUS "HTML plan page: embedding ${SP_THREE_JS}")
elseif(SP_REQUIRE_THREE_JS)
  message(FATAL_ERROR "SP_THREE_JS=${SP_THREE_JS} does not exist: run `npm ci --prefix web` "
          "(scripts/install-deps.sh --browser does) or set SP_THREE_JS")
else()
  message(STATUS "HTML plan page: ${SP_THREE_JS} not found, `plan --html` will report it "
          "(run `npm ci --prefix web` and reconfigure)")
endif()

set(embedded "")
function(sp_embed_text symbol input inline_script)
  set(output "${CMAKE_CURRENT_BINARY_DIR}/${symbol}.cc")
  add_custom_command(OUTPUT "${output}"
    COMMAND ${CMAKE_COMMAND} "-DINPUT=${input}" "-DOUTPUT=${output}" "-DSYMBOL=${symbol}" "-DINLINE_SCRIPT=${inline_script}"
            -P "${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake"
    DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake" ${input}
    COMMENT "Embedding ${symbol}" VERBATIM)
  set(embedded ${embedded} "${output}" PARENT_SCOPE)
endfunction()
sp_embed_text(sp_page_three_js "${three_input}" ON)
sp_embed_text(sp_page_template "${CMAKE_CURRENT_SOURCE_DIR}/plan_page.html" OFF)
sp_embed_text(sp_page_script "${CMAKE_CURRENT_SOURCE_DIR}/plan_page.js" ON)

sp_module(render_page
  SOURCES plan_page.cc base64.cc ${embedded}
  PUBLIC_DEPS core_plan core_mesh core_common absl::status absl::statusor
  PRIVATE_DEPS core_render nlohmann_json::nlohmann_json absl::strings)
