sp_module(mesh
  SOURCES mesh_reader.cc build_mesh.cc mesh_report.cc edge_uses.cc vertex_faces.cc load_mesh.cc mesh_writer.cc
    part_generators.cc
  PUBLIC_DEPS core_common absl::status absl::statusor absl::strings)
