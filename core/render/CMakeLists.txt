# Pictures of plans: coloured PLY and PNG (ray cast through core/visibility's RayCaster).
sp_module(render
  SOURCES plan_render.cc bitmap_font.cc cad_face_colors.cc
  PUBLIC_DEPS core_plan core_mesh core_common absl::status absl::statusor
  PRIVATE_DEPS core_visibility PNG::PNG TBB::tbb absl::strings)
