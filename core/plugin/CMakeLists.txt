sp_module(plugin SOURCES plugin_loader.cc PUBLIC_DEPS core_common absl::statusor PRIVATE_DEPS absl::strings ${CMAKE_DL_LIBS})
target_compile_definitions(core_plugin PRIVATE SP_PLUGIN_BUILD_DIR="${SP_PLUGIN_OUTPUT_DIR}")
