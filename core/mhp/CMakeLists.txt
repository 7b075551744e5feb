# Maximum hemispherical partitioning: the exact sweep and its brute-force reference.
sp_module(mhp
  SOURCES merged_instance.cc mhp_sweep.cc mhp_brute_force.cc duplicate_normals.cc
  PUBLIC_DEPS core_spherical core_common absl::status absl::statusor
  PRIVATE_DEPS absl::strings)
