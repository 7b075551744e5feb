# Maximum hemispherical partitioning: the exact sweep and its brute-force reference.
sp_module(mhp
  SOURCES merged_instance.cc sliding_window.cc circle_order.cc separable_assignments.cc circle_candidates.cc
    on_circle_search.cc mhp_sweep.cc mhp_brute_force.cc duplicate_normals.cc
  PUBLIC_DEPS core_spherical core_common absl::status absl::statusor
  PRIVATE_DEPS absl::strings TBB::tbb)
