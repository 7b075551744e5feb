sp_module(gauss_image
  SOURCES gauss_image.cc
  PUBLIC_DEPS core_common absl::status absl::statusor
  PRIVATE_DEPS TBB::tbb absl::strings)
