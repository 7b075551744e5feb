# The only module that includes Embree (linked PRIVATE; no Embree type in a public header).
sp_module(visibility
  SOURCES tool.cc embree_scene.cc inflated_pieces.cc support_plane.cc accessibility_oracle.cc ray_caster.cc face_access.cc visibility_map.cc
    visibility_cone.cc spatial_order.cc cluster_dual.cc
  PUBLIC_DEPS core_spherical core_sampling core_mesh core_common absl::status absl::statusor
    absl::strings
  PRIVATE_DEPS embree TBB::tbb)
