sp_module(sampling
  SOURCES surface_samples.cc sphere_directions.cc
  PUBLIC_DEPS core_mesh core_common absl::status absl::statusor absl::strings)
