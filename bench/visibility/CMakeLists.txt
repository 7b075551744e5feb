# Accessibility benchmarks (docs/PERFORMANCE.md, "Accessibility"). CGAL's AABB tree is GPL-3.0:
# it is used only here, as a baseline, never in core/.
add_executable(visibility_bench visibility_bench.cc)
target_link_libraries(visibility_bench PRIVATE core_visibility core_sampling core_mesh
  benchmark::benchmark CGAL::CGAL TBB::tbb sp_options sp_sanitizers)
target_compile_definitions(visibility_bench PRIVATE SP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The drivers that time the plan's stages link the executables' operator new (app/memory).
# CPU time of the visibility stage's maps and cones and of the per-face start checks and rows.
add_executable(stage_cpu stage_cpu.cc)
target_link_libraries(stage_cpu PRIVATE core_visibility core_sampling core_mesh sp_huge_page_new sp_options sp_sanitizers)

# Wall and CPU time of the accessibility oracle's build alone (the plan's scene stage).
add_executable(scene_build scene_build.cc)
target_link_libraries(scene_build PRIVATE core_visibility core_mesh TBB::tbb sp_huge_page_new sp_options sp_sanitizers)

# CPU time of the visibility maps sample by sample against ComputeVisibilityMaps' blocks.
add_executable(map_blocks_cpu map_blocks_cpu.cc)
target_link_libraries(map_blocks_cpu PRIVATE core_visibility core_sampling core_mesh TBB::tbb sp_huge_page_new sp_options
  sp_sanitizers)
