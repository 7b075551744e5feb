# The pipeline: samples -> Gauss image -> accessibility and duals -> MHP -> face assignment.
sp_module(plan
  SOURCES plan_setups.cc plan_context.cc face_assignment.cc setup_geometry.cc
  PUBLIC_DEPS core_visibility core_mhp core_gauss_image core_sampling core_mesh core_common
    absl::status absl::statusor
  PRIVATE_DEPS TBB::tbb absl::strings)
