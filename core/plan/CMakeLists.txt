# The pipeline: samples -> Gauss image -> accessibility and duals -> MHP -> face assignment.
sp_module(plan
  SOURCES plan_options.cc visibility_stage.cc mhp_stage.cc direction_search.cc local_refinement.cc
    more_setups.cc plan_report.cc plan_ranking.cc plan_setups.cc plan_context.cc face_assignment.cc
    setup_geometry.cc part_frame.cc
  PUBLIC_DEPS core_visibility core_mhp core_gauss_image core_sampling core_mesh core_common
    absl::status absl::statusor
  PRIVATE_DEPS TBB::tbb absl::strings)
