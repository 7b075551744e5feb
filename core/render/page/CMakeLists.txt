# The self-contained HTML page of a plan (plan_page.h): the page's own template and script, and
# three.js from the npm registry (web/package-lock.json pins it; scripts/install-deps.sh runs
# `npm ci` in web/), all embedded into the library at build time, so generating a page needs
# neither node nor a network. three.js is an ordinary build dependency: without it the configure
# step fails, unless SP_HTML=OFF builds everything else with a PlanPageHtml that is
# FailedPrecondition.
set(SP_THREE_JS "${PROJECT_SOURCE_DIR}/web/node_modules/three/build/three.cjs" CACHE FILEPATH
    "three.js (CommonJS build) embedded into the HTML plan page")
option(SP_HTML "Embed three.js for the HTML plan page (plan --html, PlanRequest.html_page)" ON)

set(three_input "")
if(NOT SP_HTML)
  message(STATUS "HTML plan page: off (SP_HTML=OFF), `plan --html` will report it")
elseif(EXISTS "${SP_THREE_JS}")
  set(three_input "${SP_THREE_JS}")
  message(STATUS "HTML plan page: embedding ${SP_THREE_JS}")
else()
  message(FATAL_ERROR "three.js for the HTML plan page is missing (SP_THREE_JS=${SP_THREE_JS}): "
          "run scripts/install-deps.sh (it runs `npm ci` in web/ as web/package-lock.json pins it), "
          "or set SP_THREE_JS, or configure with -DSP_HTML=OFF to build without the page")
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
