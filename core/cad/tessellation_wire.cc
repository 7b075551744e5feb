#include "core/cad/tessellation_wire.h"

#include <cstdint>
#include <cstring>
#include <type_traits>

#include "absl/strings/str_cat.h"
#include "core/common/field_error.h"
#include "core/common/status_macros.h"

namespace sp {
namespace {

constexpr uint32_t kRequestMagic = 0x53505251;  // "SPRQ"
constexpr uint32_t kReplyMagic = 0x53505250;    // "SPRP"

class Writer {
 public:
  template <typename T>
  void Put(T v) {
    static_assert(std::is_trivially_copyable<T>::value, "plain values only");
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out_.append(b, sizeof(T));
  }
  void PutString(absl::string_view s) {
    Put<uint64_t>(s.size());
    out_.append(s.data(), s.size());
  }
  template <typename T>
  void PutVector(const std::vector<T>& v) {
    Put<uint64_t>(v.size());
    for (const T& x : v) Put(x);
  }
  void PutVec3(const Vec3& v) {
    Put(v.x);
    Put(v.y);
    Put(v.z);
  }
  std::string Take() { return std::move(out_); }

 private:
  std::string out_;
};

class Reader {
 public:
  explicit Reader(absl::string_view in) : in_(in) {}
  template <typename T>
  bool Get(T* v) {
    if (in_.size() < sizeof(T)) return false;
    std::memcpy(v, in_.data(), sizeof(T));
    in_.remove_prefix(sizeof(T));
    return true;
  }
  bool GetString(std::string* s) {
    uint64_t n;
    if (!Get(&n) || n > in_.size()) return false;
    s->assign(in_.data(), n);
    in_.remove_prefix(n);
    return true;
  }
  template <typename T>
  bool GetVector(std::vector<T>* v) {
    uint64_t n;
    if (!Get(&n) || n > in_.size() / sizeof(T)) return false;
    v->resize(n);
    for (T& x : *v) Get(&x);
    return true;
  }
  bool GetVec3(Vec3* v) { return Get(&v->x) && Get(&v->y) && Get(&v->z); }
  bool done() const { return in_.empty(); }

 private:
  absl::string_view in_;
};

}  // namespace

std::string EncodeStepRequest(const StepRequest& r) {
  Writer w;
  w.Put(kRequestMagic);
  w.PutString(r.source_name);
  w.Put(r.options.deflection);
  w.Put(r.options.angular_deflection_deg);
  w.Put<int32_t>(r.options.solid);
  w.Put<uint8_t>(r.options.all_solids);
  w.PutString(r.bytes);
  return w.Take();
}

absl::StatusOr<StepRequest> DecodeStepRequest(absl::string_view bytes) {
  Reader r(bytes);
  StepRequest out;
  uint32_t magic = 0;
  int32_t solid = 0;
  uint8_t all = 0;
  if (!r.Get(&magic) || magic != kRequestMagic || !r.GetString(&out.source_name) || !r.Get(&out.options.deflection) ||
      !r.Get(&out.options.angular_deflection_deg) || !r.Get(&solid) || !r.Get(&all) || !r.GetString(&out.bytes) ||
      !r.done()) {
    return absl::InvalidArgumentError("step worker: malformed request");
  }
  out.options.solid = solid;
  out.options.all_solids = all != 0;
  return out;
}

std::string EncodeStepReply(const absl::StatusOr<CadTessellation>& reply) {
  Writer w;
  w.Put(kReplyMagic);
  w.Put<int32_t>(static_cast<int32_t>(reply.status().code()));
  if (!reply.ok()) {
    w.PutString(reply.status().message());
    w.PutString(EncodedFields(reply.status()));  // which options the message names
    return w.Take();
  }
  const CadTessellation& t = *reply;
  w.Put<uint64_t>(t.soup.points.size());
  for (const Vec3& p : t.soup.points) w.PutVec3(p);
  w.PutVector(t.soup.polygon_indices);
  w.PutVector(t.soup.polygon_offsets);
  const PartSource& s = t.source;
  w.PutString(s.format);
  w.PutVector(s.triangle_face);
  w.Put(s.face_count);
  w.PutVector(s.faces_without_triangles);
  w.Put<uint64_t>(s.solids.size());
  for (const CadSolid& solid : s.solids) {
    w.Put(solid.index);
    w.PutString(solid.name);
    w.Put(solid.faces);
    w.PutVec3(solid.bounds.min);
    w.PutVec3(solid.bounds.max);
  }
  w.Put<int32_t>(static_cast<int32_t>(s.topology));
  w.PutVector(s.planned_solids);
  w.PutString(s.unit.name);
  w.Put(s.unit.millimetres);
  w.Put(s.deflection);
  w.Put(s.angular_deflection_rad);
  w.Put(s.mesh_objects);
  w.PutString(s.note);
  return w.Take();
}

absl::StatusOr<CadTessellation> DecodeStepReply(absl::string_view bytes, const std::string& source_name) {
  const absl::Status malformed =
      absl::InvalidArgumentError(absl::StrCat(source_name, ": the STEP worker's reply is malformed"));
  Reader r(bytes);
  uint32_t magic = 0;
  int32_t code = 0;
  if (!r.Get(&magic) || magic != kReplyMagic || !r.Get(&code)) return malformed;
  if (code != 0) {
    std::string message, fields;
    if (!r.GetString(&message) || !r.GetString(&fields) || !r.done() || code < 1 || code > 16) return malformed;
    return WithEncodedFields(absl::Status(static_cast<absl::StatusCode>(code), message), fields);
  }
  CadTessellation t;
  uint64_t points = 0;
  if (!r.Get(&points) || points > bytes.size() / 24) return malformed;
  t.soup.points.resize(points);
  for (Vec3& p : t.soup.points) r.GetVec3(&p);
  PartSource& s = t.source;
  uint64_t solids = 0;
  int32_t topology = 0;
  if (!r.GetVector(&t.soup.polygon_indices) || !r.GetVector(&t.soup.polygon_offsets) || !r.GetString(&s.format) ||
      !r.GetVector(&s.triangle_face) || !r.Get(&s.face_count) || !r.GetVector(&s.faces_without_triangles) ||
      !r.Get(&solids) || solids > bytes.size()) {
    return malformed;
  }
  s.solids.resize(solids);
  for (CadSolid& solid : s.solids) {
    if (!r.Get(&solid.index) || !r.GetString(&solid.name) || !r.Get(&solid.faces) || !r.GetVec3(&solid.bounds.min) ||
        !r.GetVec3(&solid.bounds.max)) {
      return malformed;
    }
  }
  if (!r.Get(&topology) || topology < 0 || topology > static_cast<int32_t>(CadTopology::kFacesOnly) ||
      !r.GetVector(&s.planned_solids) || !r.GetString(&s.unit.name) || !r.Get(&s.unit.millimetres) ||
      !r.Get(&s.deflection) || !r.Get(&s.angular_deflection_rad) || !r.Get(&s.mesh_objects) || !r.GetString(&s.note) ||
      !r.done()) {
    return malformed;
  }
  s.topology = static_cast<CadTopology>(topology);
  // The soup's own consistency: offsets start at 0, grow, end at the index count; indices in range.
  const auto& off = t.soup.polygon_offsets;
  if (off.empty() || off.front() != 0 || off.back() != static_cast<int64_t>(t.soup.polygon_indices.size())) {
    return malformed;
  }
  for (size_t k = 1; k < off.size(); ++k) {
    if (off[k] < off[k - 1]) return malformed;
  }
  for (int32_t i : t.soup.polygon_indices) {
    if (i < 0 || static_cast<uint64_t>(i) >= points) return malformed;
  }
  return t;
}

}  // namespace sp
