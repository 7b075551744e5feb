#include "core/cad/threemf_io.h"

#include <cmath>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "Model/COM/NMR_DLLInterfaces.h"
#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"

namespace sp {
namespace {

namespace n = ::NMR;

// A lib3mf instance: the v1 interface passes them as PLib3MFBase* (a void**).
using Handle = n::PLib3MFBase*;

constexpr int kMaxComponentDepth = 32;

// Owns one lib3mf reference (every _Outptr_ of the v1 interface must be released).
class Ref {
 public:
  Ref() = default;
  ~Ref() {
    if (p_ != nullptr) n::lib3mf_release(p_);
  }
  Ref(const Ref&) = delete;
  Ref& operator=(const Ref&) = delete;
  Handle* out() { return &p_; }
  Handle get() const { return p_; }

 private:
  Handle p_ = nullptr;
};

std::string LastError(Handle instance) {
  DWORD code = 0;
  LPCSTR message = nullptr;
  if (instance != nullptr && n::lib3mf_getlasterror(instance, &code, &message) == LIB3MF_OK && message != nullptr &&
      *message != '\0') {
    return absl::StrCat(message, " (lib3mf error ", code, ")");
  }
  return absl::StrCat("lib3mf error ", code);
}

absl::Status Error(const std::string& source, const std::string& what) {
  return absl::InvalidArgumentError(absl::StrCat(source, ": ", what));
}

Affine3 FromTransform(const n::MODELTRANSFORM& t) {
  Affine3 a;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) a[4 * r + c] = t.m_fFields[r][c];
  }
  return a;
}

n::MODELTRANSFORM ToTransform(const Affine3& a) {
  n::MODELTRANSFORM t;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) t.m_fFields[r][c] = static_cast<float>(a[4 * r + c]);
  }
  return t;
}

// outer(inner(p)).
Affine3 Compose(const Affine3& outer, const Affine3& inner) {
  Affine3 out{};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      double v = c == 3 ? outer[4 * r + 3] : 0.0;
      for (int k = 0; k < 3; ++k) v += outer[4 * r + k] * inner[4 * k + c];
      out[4 * r + c] = v;
    }
  }
  return out;
}

Vec3 Apply(const Affine3& a, const Vec3& p) {
  return {a[0] * p.x + a[1] * p.y + a[2] * p.z + a[3], a[4] * p.x + a[5] * p.y + a[6] * p.z + a[7],
          a[8] * p.x + a[9] * p.y + a[10] * p.z + a[11]};
}

bool IsIdentity(const Affine3& a) { return a == kIdentityAffine; }

LengthUnit UnitOf(DWORD unit) {
  switch (unit) {
    case n::MODELUNIT_MICROMETER:
      return {"micron", 1e-3};
    case n::MODELUNIT_MILLIMETER:
      return {"mm", 1.0};
    case n::MODELUNIT_CENTIMETER:
      return {"cm", 10.0};
    case n::MODELUNIT_INCH:
      return {"inch", 25.4};
    case n::MODELUNIT_FOOT:
      return {"foot", 304.8};
    case n::MODELUNIT_METER:
      return {"m", 1000.0};
    default:
      return {absl::StrCat("unit ", unit), 0.0};
  }
}

class Reader {
 public:
  Reader(Handle model, const std::string& source, const ReadLimits& limits, CadTessellation* out)
      : model_(model), source_(source), limits_(limits), out_(out) {}

  absl::Status AddObject(Handle object, const Affine3& transform, int depth) {
    if (depth > kMaxComponentDepth) {
      return Error(source_, absl::StrCat("components nest deeper than ", kMaxComponentDepth, " levels"));
    }
    DWORD id = 0;
    if (n::lib3mf_resource_getresourceid(object, &id) != LIB3MF_OK) return Error(source_, LastError(object));
    DWORD type = n::MODELOBJECTTYPE_MODEL;
    if (n::lib3mf_object_gettype(object, &type) != LIB3MF_OK) return Error(source_, LastError(object));
    if (type == n::MODELOBJECTTYPE_SUPPORT || type == n::MODELOBJECTTYPE_SOLIDSUPPORT) {
      ++skipped_supports_;
      return absl::OkStatus();
    }
    BOOL is_mesh = false, is_components = false;
    if (n::lib3mf_object_ismeshobject(object, &is_mesh) != LIB3MF_OK ||
        n::lib3mf_object_iscomponentsobject(object, &is_components) != LIB3MF_OK) {
      return Error(source_, LastError(object));
    }
    if (is_mesh) return AddMesh(id, transform);
    if (!is_components) return absl::OkStatus();
    Ref components;
    if (n::lib3mf_model_getcomponentsobjectbyid(model_, id, components.out()) != LIB3MF_OK) {
      return Error(source_, LastError(model_));
    }
    DWORD count = 0;
    if (n::lib3mf_componentsobject_getcomponentcount(components.get(), &count) != LIB3MF_OK) {
      return Error(source_, LastError(components.get()));
    }
    for (DWORD c = 0; c < count; ++c) {
      Ref component, child;
      if (n::lib3mf_componentsobject_getcomponent(components.get(), c, component.out()) != LIB3MF_OK ||
          n::lib3mf_component_getobjectresource(component.get(), child.out()) != LIB3MF_OK) {
        return Error(source_, absl::StrCat("object ", id, " component ", c, ": ", LastError(components.get())));
      }
      Affine3 local = kIdentityAffine;
      BOOL has_transform = false;
      n::lib3mf_component_hastransform(component.get(), &has_transform);
      if (has_transform) {
        n::MODELTRANSFORM t;
        if (n::lib3mf_component_gettransform(component.get(), &t) != LIB3MF_OK) {
          return Error(source_, LastError(component.get()));
        }
        local = FromTransform(t);
      }
      SP_RETURN_IF_ERROR(AddObject(child.get(), Compose(transform, local), depth + 1));
    }
    return absl::OkStatus();
  }

  int skipped_supports() const { return skipped_supports_; }

 private:
  absl::Status AddMesh(DWORD id, const Affine3& transform) {
    Ref mesh;
    if (n::lib3mf_model_getmeshobjectbyid(model_, id, mesh.out()) != LIB3MF_OK) {
      return Error(source_, LastError(model_));
    }
    DWORD vertex_count = 0, triangle_count = 0;
    if (n::lib3mf_meshobject_getvertexcount(mesh.get(), &vertex_count) != LIB3MF_OK ||
        n::lib3mf_meshobject_gettrianglecount(mesh.get(), &triangle_count) != LIB3MF_OK) {
      return Error(source_, LastError(mesh.get()));
    }
    if (static_cast<int64_t>(out_->soup.points.size()) + vertex_count > limits_.max_elements ||
        out_->soup.polygon_count() + triangle_count > limits_.max_elements) {
      return Error(source_, absl::StrCat("more than ", limits_.max_elements,
                                         " vertices or triangles once every build item is placed"));
    }
    if (triangle_count == 0) return absl::OkStatus();
    std::vector<n::MODELMESHVERTEX> vertices(vertex_count);
    std::vector<n::MODELMESHTRIANGLE> triangles(triangle_count);
    DWORD got = 0;
    if ((vertex_count > 0 &&
         n::lib3mf_meshobject_getvertices(mesh.get(), vertices.data(), vertex_count, &got) != LIB3MF_OK) ||
        n::lib3mf_meshobject_gettriangleindices(mesh.get(), triangles.data(), triangle_count, &got) != LIB3MF_OK) {
      return Error(source_, LastError(mesh.get()));
    }
    const int32_t base = static_cast<int32_t>(out_->soup.points.size());
    const bool identity = IsIdentity(transform);
    for (DWORD v = 0; v < vertex_count; ++v) {
      const float* p = vertices[v].m_fPosition;
      const Vec3 local{p[0], p[1], p[2]};
      const Vec3 placed = identity ? local : Apply(transform, local);
      if (!IsFinite(placed)) {
        return Error(source_, absl::StrCat("object ", id, " vertex ", v, " has a coordinate that is not finite"));
      }
      out_->soup.points.push_back(placed);
    }
    for (DWORD t = 0; t < triangle_count; ++t) {
      int32_t corners[3];
      for (int c = 0; c < 3; ++c) {
        const DWORD index = triangles[t].m_nIndices[c];
        if (index >= vertex_count) {
          return Error(source_, absl::StrCat("object ", id, " triangle ", t, " has vertex index ", index,
                                             " out of range (", vertex_count, " vertices)"));
        }
        corners[c] = base + static_cast<int32_t>(index);
      }
      out_->soup.AddPolygon(corners, corners + 3);
    }
    ++out_->source.mesh_objects;
    return absl::OkStatus();
  }

  Handle model_;
  const std::string& source_;
  const ReadLimits& limits_;
  CadTessellation* out_;
  int skipped_supports_ = 0;
};

}  // namespace

absl::StatusOr<CadTessellation> Read3mf(absl::string_view bytes, const std::string& source_name,
                                        const ReadLimits& limits) {
  if (bytes.empty()) return Error(source_name, "the file is empty");
  Ref model, reader;
  if (n::lib3mf_createmodel(model.out()) != LIB3MF_OK) return absl::InternalError("lib3mf: cannot create a model");
  if (n::lib3mf_model_queryreader(model.get(), "3mf", reader.out()) != LIB3MF_OK) {
    return absl::InternalError(absl::StrCat("lib3mf: no 3mf reader: ", LastError(model.get())));
  }
  // lib3mf reads from a mutable buffer.
  std::vector<BYTE> buffer(bytes.begin(), bytes.end());
  if (n::lib3mf_reader_readfrombuffer(reader.get(), buffer.data(), buffer.size()) != LIB3MF_OK) {
    return Error(source_name, absl::StrCat("not a 3MF package lib3mf can read: ", LastError(reader.get())));
  }
  CadTessellation out;
  out.source.format = "3mf";
  DWORD unit = n::MODELUNIT_MILLIMETER;
  n::lib3mf_model_getunit(model.get(), &unit);
  out.source.unit = UnitOf(unit);

  Reader walker(model.get(), source_name, limits, &out);
  Ref items;
  if (n::lib3mf_model_getbuilditems(model.get(), items.out()) != LIB3MF_OK) {
    return Error(source_name, LastError(model.get()));
  }
  int item_index = 0;
  for (BOOL has_next = false; n::lib3mf_builditemiterator_movenext(items.get(), &has_next) == LIB3MF_OK && has_next;
       ++item_index) {
    Ref item, object;
    if (n::lib3mf_builditemiterator_getcurrent(items.get(), item.out()) != LIB3MF_OK ||
        n::lib3mf_builditem_getobjectresource(item.get(), object.out()) != LIB3MF_OK) {
      return Error(source_name, absl::StrCat("build item ", item_index, ": ", LastError(items.get())));
    }
    Affine3 transform = kIdentityAffine;
    BOOL has_transform = false;
    n::lib3mf_builditem_hasobjecttransform(item.get(), &has_transform);
    if (has_transform) {
      n::MODELTRANSFORM t;
      if (n::lib3mf_builditem_getobjecttransform(item.get(), &t) != LIB3MF_OK) {
        return Error(source_name, LastError(item.get()));
      }
      transform = FromTransform(t);
    }
    SP_RETURN_IF_ERROR(walker.AddObject(object.get(), transform, 0));
  }
  if (out.soup.polygon_count() == 0) {
    return Error(source_name,
                 absl::StrCat("no build item places a mesh with triangles (", item_index, " build items)"));
  }
  if (walker.skipped_supports() > 0) {
    out.source.note = absl::StrCat(walker.skipped_supports(), " support object(s) skipped");
  }
  return out;
}

absl::StatusOr<std::string> Write3mf(const ThreeMfModel& spec) {
  DWORD unit;
  if (spec.unit == "micron") {
    unit = n::MODELUNIT_MICROMETER;
  } else if (spec.unit == "mm") {
    unit = n::MODELUNIT_MILLIMETER;
  } else if (spec.unit == "cm") {
    unit = n::MODELUNIT_CENTIMETER;
  } else if (spec.unit == "inch") {
    unit = n::MODELUNIT_INCH;
  } else if (spec.unit == "foot") {
    unit = n::MODELUNIT_FOOT;
  } else if (spec.unit == "m") {
    unit = n::MODELUNIT_METER;
  } else {
    return absl::InvalidArgumentError(
        absl::StrCat("3mf unit '", spec.unit, "' (expected micron, mm, cm, inch, foot, m)"));
  }
  Ref model;
  if (n::lib3mf_createmodel(model.out()) != LIB3MF_OK) return absl::InternalError("lib3mf: cannot create a model");
  n::lib3mf_model_setunit(model.get(), unit);
  std::vector<std::unique_ptr<Ref>> objects;
  for (size_t k = 0; k < spec.objects.size(); ++k) {
    const ThreeMfObject& o = spec.objects[k];
    objects.push_back(std::make_unique<Ref>());
    Ref& handle = *objects.back();
    if (o.components.empty()) {
      if (n::lib3mf_model_addmeshobject(model.get(), handle.out()) != LIB3MF_OK) {
        return absl::InternalError(LastError(model.get()));
      }
      std::vector<n::MODELMESHVERTEX> vertices(o.mesh.vertices.size());
      for (size_t v = 0; v < vertices.size(); ++v) {
        for (int c = 0; c < 3; ++c) vertices[v].m_fPosition[c] = static_cast<float>(o.mesh.vertices[v][c]);
      }
      std::vector<n::MODELMESHTRIANGLE> triangles(o.mesh.faces.size());
      for (size_t f = 0; f < triangles.size(); ++f) {
        for (int c = 0; c < 3; ++c) triangles[f].m_nIndices[c] = static_cast<DWORD>(o.mesh.faces[f][c]);
      }
      if (n::lib3mf_meshobject_setgeometry(handle.get(), vertices.data(), static_cast<DWORD>(vertices.size()),
                                           triangles.data(), static_cast<DWORD>(triangles.size())) != LIB3MF_OK) {
        return absl::InvalidArgumentError(absl::StrCat("3mf object ", k, ": ", LastError(handle.get())));
      }
    } else {
      if (n::lib3mf_model_addcomponentsobject(model.get(), handle.out()) != LIB3MF_OK) {
        return absl::InternalError(LastError(model.get()));
      }
      for (const auto& [index, affine] : o.components) {
        if (index < 0 || index >= static_cast<int>(k)) {
          return absl::InvalidArgumentError(
              absl::StrCat("3mf object ", k, ": component object ", index, " is not an earlier object"));
        }
        n::MODELTRANSFORM t = ToTransform(affine);
        Ref component;
        if (n::lib3mf_componentsobject_addcomponent(handle.get(), objects[index]->get(), &t, component.out()) !=
            LIB3MF_OK) {
          return absl::InvalidArgumentError(absl::StrCat("3mf object ", k, ": ", LastError(handle.get())));
        }
      }
    }
  }
  for (const auto& [index, affine] : spec.build) {
    if (index < 0 || index >= static_cast<int>(objects.size())) {
      return absl::InvalidArgumentError(absl::StrCat("3mf build item: object ", index, " does not exist"));
    }
    n::MODELTRANSFORM t = ToTransform(affine);
    Ref item;
    if (n::lib3mf_model_addbuilditem(model.get(), objects[index]->get(), &t, item.out()) != LIB3MF_OK) {
      return absl::InvalidArgumentError(absl::StrCat("3mf build item: ", LastError(model.get())));
    }
  }
  Ref writer;
  if (n::lib3mf_model_querywriter(model.get(), "3mf", writer.out()) != LIB3MF_OK) {
    return absl::InternalError(LastError(model.get()));
  }
  ULONG64 size = 0;
  if (n::lib3mf_writer_getstreamsize(writer.get(), &size) != LIB3MF_OK) {
    return absl::InternalError(LastError(writer.get()));
  }
  std::string bytes(size, '\0');
  if (n::lib3mf_writer_writetobuffer(writer.get(), reinterpret_cast<BYTE*>(bytes.data()), size) != LIB3MF_OK) {
    return absl::InternalError(LastError(writer.get()));
  }
  return bytes;
}

}  // namespace sp
