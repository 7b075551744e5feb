add_library(core_common INTERFACE)
target_include_directories(core_common INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(core_common INTERFACE absl::status absl::statusor absl::strings TBB::tbb)
