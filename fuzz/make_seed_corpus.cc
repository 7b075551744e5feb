// fuzz_make_seeds OUT_DIR: writes the generated part of the seed corpora, one folder per fuzzer
// (OUT_DIR/<target>/), from the part generators of core/mesh/part_generators.h. scripts/fuzz.sh
// adds the real parts of examples/ as further seeds of the STL and OBJ fuzzers. Deterministic.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "core/cad/threemf_io.h"
#include "core/common/vec3.h"
#include "core/mesh/mesh_writer.h"
#include "core/mesh/part_generators.h"
#include "setupplanner/v1/setup_planner.pb.h"

namespace {

namespace v1 = ::setupplanner::v1;

bool Write(const std::string& dir, const std::string& name, const std::string& bytes) {
  std::filesystem::create_directories(dir);
  const absl::Status status = sp::WriteFileBytes(dir + "/" + name, bytes);
  if (!status.ok()) std::fprintf(stderr, "%s\n", std::string(status.message()).c_str());
  return status.ok();
}

std::string MhpJson(const sp::TriangleMesh& mesh, size_t max_normals, bool with_duals) {
  std::string normals, weights, duals;
  const size_t n = std::min(mesh.faces.size(), max_normals);
  for (size_t f = 0; f < n; ++f) {
    const sp::Vec3 v = sp::FaceNormalScaled(mesh, static_cast<int32_t>(f));
    const std::string sep = f == 0 ? "" : ", ";
    char buf[200];
    std::snprintf(buf, sizeof(buf), "[%.17g, %.17g, %.17g]", v.x, v.y, v.z);
    normals += sep + buf;
    weights += sep + std::to_string(1 + f % 3);
    duals += sep + (f % 2 == 0 ? std::string("null") : "[" + std::string(buf) + ", [0, 0, 1]]");
  }
  std::string json = "{\"normals\": [" + normals + "], \"weights\": [" + weights + "]";
  if (with_duals) json += ", \"duals\": [" + duals + "]";
  return json + "}\n";
}

// The credentials framing FuzzPlanRequest reads: a count byte, then each value with a 2-byte
// little-endian length, then the request.
std::string WithCredentials(const std::vector<std::string>& values, const std::string& request) {
  std::string bytes(1, static_cast<char>(values.size()));
  for (const std::string& value : values) {
    bytes += static_cast<char>(value.size() & 0xff);
    bytes += static_cast<char>(value.size() >> 8);
    bytes += value;
  }
  return bytes + request;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_seeds OUT_DIR\n");
    return 2;
  }
  const std::string out = argv[1];
  bool ok = true;
  for (const std::string part : {"box", "slot", "pocket_box", "overhang", "bowl"}) {
    sp::PartOptions options;
    options.resolution = 1;
    absl::StatusOr<sp::TriangleMesh> mesh = sp::MakePart(part, options);
    if (!mesh.ok()) {
      std::fprintf(stderr, "%s: %s\n", part.c_str(), std::string(mesh.status().message()).c_str());
      return 1;
    }
    ok &= Write(out + "/stl_ascii", part + ".stl", sp::SerializeStl(*mesh, sp::StlEncoding::kAscii));
    ok &= Write(out + "/stl_binary", part + ".body", sp::SerializeStl(*mesh, sp::StlEncoding::kBinary).substr(84));
    ok &= Write(out + "/obj", part + ".obj", sp::SerializeObj(*mesh));
    ok &= Write(out + "/off", part + ".off", sp::SerializeOff(*mesh));
    ok &= Write(out + "/ply", part + "_ascii.ply", sp::SerializePly(*mesh, sp::PlyEncoding::kAscii));
    ok &= Write(out + "/ply", part + "_le.ply", sp::SerializePly(*mesh, sp::PlyEncoding::kBinaryLittleEndian));
    ok &= Write(out + "/ply", part + "_be.ply", sp::SerializePly(*mesh, sp::PlyEncoding::kBinaryBigEndian));
    sp::ThreeMfModel model;
    model.objects.push_back({*mesh, {}});
    model.objects.push_back({{}, {{0, sp::kIdentityAffine}, {0, {0, -1, 0, 3, 1, 0, 0, 0, 0, 0, 1, 1}}}});
    model.build.push_back({1, {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 2}});
    absl::StatusOr<std::string> threemf = sp::Write3mf(model);
    ok &= threemf.ok() && Write(out + "/threemf", part + ".3mf", *threemf);
    ok &= Write(out + "/mhp_json", part + "_6.json", MhpJson(*mesh, 6, false));
    ok &= Write(out + "/mhp_json", part + "_6_duals.json", MhpJson(*mesh, 6, true));
    ok &= Write(out + "/mhp_json", part + "_40.json", MhpJson(*mesh, 40, false));

    v1::PlanRequest arrays;
    for (const sp::Vec3& v : mesh->vertices) {
      for (int c = 0; c < 3; ++c) arrays.mutable_mesh()->mutable_arrays()->add_coordinates(v[c]);
    }
    for (const sp::Face& f : mesh->faces) {
      for (int c = 0; c < 3; ++c) arrays.mutable_mesh()->mutable_arrays()->add_indices(f[c]);
    }
    arrays.mutable_tool()->set_radius(0.5);
    arrays.mutable_tool()->set_length(10);
    arrays.mutable_options()->set_setups(3);
    arrays.mutable_options()->set_seed(7);
    ok &= Write(out + "/plan_request", part + "_arrays.pb", arrays.SerializeAsString());
    v1::PlanRequest file;
    file.mutable_mesh()->mutable_file()->set_format(v1::MESH_FORMAT_OBJ);
    file.mutable_mesh()->mutable_file()->set_data(sp::SerializeObj(*mesh));
    file.mutable_mesh()->mutable_file()->set_name(part + ".obj");
    file.mutable_load()->set_weld_relative_tolerance(1e-6);
    file.mutable_tool()->set_radius(2);
    file.mutable_options()->set_clusters(64);
    file.mutable_options()->set_directions(64);
    file.mutable_options()->set_stepover(0.1);
    ok &= Write(out + "/plan_request", part + "_file.pb", file.SerializeAsString());
    // The same requests behind credentials (fuzz_entry_points.h, FuzzPlanRequest): the known token,
    // then many values and one huge one.
    ok &= Write(out + "/plan_request", part + "_token.bin",
                WithCredentials({"Bearer fuzz-planner"}, arrays.SerializeAsString()));
    ok &= Write(out + "/plan_request", part + "_many.bin",
                WithCredentials(std::vector<std::string>(40, "Bearer x"), file.SerializeAsString()));
    ok &= Write(out + "/plan_request", part + "_huge.bin",
                WithCredentials({"Bearer " + std::string(60000, 'k')}, arrays.SerializeAsString()));
  }
  return ok ? 0 : 1;
}
