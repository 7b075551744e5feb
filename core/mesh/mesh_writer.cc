#include "core/mesh/mesh_writer.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/common/status_macros.h"

namespace sp {
namespace {

template <typename T>
void AppendRaw(std::string& out, T value, bool big_endian = false) {
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  if (big_endian) std::reverse(raw, raw + sizeof(T));
  out.append(raw, sizeof(T));
}

// %.17g round-trips every double exactly.
std::string Num(double v) { return absl::StrFormat("%.17g", v); }

}  // namespace

std::string SerializeStl(const TriangleMesh& mesh, StlEncoding encoding) {
  std::string out;
  if (encoding == StlEncoding::kBinary) {
    out.assign(80, '\0');
    const char kHeader[] = "setup-planner binary STL";
    std::memcpy(out.data(), kHeader, sizeof(kHeader) - 1);
    AppendRaw<uint32_t>(out, static_cast<uint32_t>(mesh.faces.size()));
    for (size_t f = 0; f < mesh.faces.size(); ++f) {
      const Vec3 n = FaceNormal(mesh, static_cast<int32_t>(f));
      for (int c = 0; c < 3; ++c) AppendRaw<float>(out, static_cast<float>(n[c]));
      for (int k = 0; k < 3; ++k) {
        const Vec3& v = mesh.vertices[mesh.faces[f][k]];
        for (int c = 0; c < 3; ++c) AppendRaw<float>(out, static_cast<float>(v[c]));
      }
      AppendRaw<uint16_t>(out, 0);
    }
    return out;
  }
  out = "solid setup_planner\n";
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const Vec3 n = FaceNormal(mesh, static_cast<int32_t>(f));
    absl::StrAppend(&out, "  facet normal ", Num(n.x), " ", Num(n.y), " ", Num(n.z), "\n    outer loop\n");
    for (int k = 0; k < 3; ++k) {
      const Vec3& v = mesh.vertices[mesh.faces[f][k]];
      absl::StrAppend(&out, "      vertex ", Num(v.x), " ", Num(v.y), " ", Num(v.z), "\n");
    }
    out += "    endloop\n  endfacet\n";
  }
  out += "endsolid setup_planner\n";
  return out;
}

std::string SerializeObj(const TriangleMesh& mesh) {
  std::string out = "# setup-planner\n";
  for (const Vec3& v : mesh.vertices) absl::StrAppend(&out, "v ", Num(v.x), " ", Num(v.y), " ", Num(v.z), "\n");
  for (const Face& t : mesh.faces) absl::StrAppend(&out, "f ", t[0] + 1, " ", t[1] + 1, " ", t[2] + 1, "\n");
  return out;
}

std::string SerializeOff(const TriangleMesh& mesh) {
  std::string out = absl::StrCat("OFF\n", mesh.vertices.size(), " ", mesh.faces.size(), " 0\n");
  for (const Vec3& v : mesh.vertices) absl::StrAppend(&out, Num(v.x), " ", Num(v.y), " ", Num(v.z), "\n");
  for (const Face& t : mesh.faces) absl::StrAppend(&out, "3 ", t[0], " ", t[1], " ", t[2], "\n");
  return out;
}

std::string SerializePly(const TriangleMesh& mesh, PlyEncoding encoding,
                         const std::vector<std::array<uint8_t, 3>>& face_colors) {
  const bool colors = face_colors.size() == mesh.faces.size() && !mesh.faces.empty();
  const char* format = encoding == PlyEncoding::kAscii                ? "ascii"
                       : encoding == PlyEncoding::kBinaryLittleEndian ? "binary_little_endian"
                                                                      : "binary_big_endian";
  std::string out =
      absl::StrCat("ply\nformat ", format, " 1.0\ncomment setup-planner\nelement vertex ", mesh.vertices.size(),
                   "\nproperty double x\nproperty double y\nproperty double z\n"
                   "element face ",
                   mesh.faces.size(), "\nproperty list uchar int vertex_indices\n");
  if (colors) out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out += "end_header\n";
  if (encoding == PlyEncoding::kAscii) {
    for (const Vec3& v : mesh.vertices) absl::StrAppend(&out, Num(v.x), " ", Num(v.y), " ", Num(v.z), "\n");
    for (size_t f = 0; f < mesh.faces.size(); ++f) {
      const Face& t = mesh.faces[f];
      absl::StrAppend(&out, "3 ", t[0], " ", t[1], " ", t[2]);
      if (colors) {
        absl::StrAppend(&out, " ", face_colors[f][0], " ", face_colors[f][1], " ", face_colors[f][2]);
      }
      out += "\n";
    }
    return out;
  }
  const bool big = encoding == PlyEncoding::kBinaryBigEndian;
  for (const Vec3& v : mesh.vertices) {
    for (int c = 0; c < 3; ++c) AppendRaw<double>(out, v[c], big);
  }
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    AppendRaw<uint8_t>(out, 3);
    for (int k = 0; k < 3; ++k) AppendRaw<int32_t>(out, mesh.faces[f][k], big);
    if (colors) {
      for (int c = 0; c < 3; ++c) AppendRaw<uint8_t>(out, face_colors[f][c]);
    }
  }
  return out;
}

absl::Status WriteFileBytes(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": cannot write: ", std::strerror(errno)));
  }
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return absl::InvalidArgumentError(absl::StrCat(path, ": write failed: ", std::strerror(errno)));
  }
  return absl::OkStatus();
}

absl::Status WriteMeshFile(const std::string& path, const TriangleMesh& mesh) {
  SP_ASSIGN_OR_RETURN(MeshFormat format, MeshFormatFromPath(path));
  switch (format) {
    case MeshFormat::kStl:
      return WriteFileBytes(path, SerializeStl(mesh, StlEncoding::kBinary));
    case MeshFormat::kObj:
      return WriteFileBytes(path, SerializeObj(mesh));
    case MeshFormat::kOff:
      return WriteFileBytes(path, SerializeOff(mesh));
    case MeshFormat::kPly:
      return WriteFileBytes(path, SerializePly(mesh, PlyEncoding::kBinaryLittleEndian));
    case MeshFormat::kStep:
    case MeshFormat::k3mf:
      return absl::InvalidArgumentError(absl::StrCat(path, ": writing ", MeshFormatName(format),
                                                     " is not supported (write .stl, .obj, .ply or .off)"));
  }
  return absl::InvalidArgumentError(path + ": unknown format");
}

}  // namespace sp
