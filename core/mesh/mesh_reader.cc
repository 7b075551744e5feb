#include "core/mesh/mesh_reader.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "core/common/status_macros.h"

namespace sp {
namespace {

absl::Status Error(const std::string& source, const std::string& what) {
  return absl::InvalidArgumentError(absl::StrCat(source, ": ", what));
}

// Checks the StopToken once every 65,536 calls, so a cancelled or expired request stops a large
// parse within a few milliseconds at a negligible cost per line.
class StopPoll {
 public:
  explicit StopPoll(const StopToken& stop) : stop_(stop) {}
  absl::Status Tick() { return (++count_ & 0xFFFF) == 0 ? stop_.Check() : absl::OkStatus(); }

 private:
  const StopToken& stop_;
  uint32_t count_ = 0;
};

// Splits text into lines with 1-based numbers; tolerates \r\n.
class LineReader {
 public:
  explicit LineReader(absl::string_view text) : text_(text) {}
  bool Next(absl::string_view* line) {
    if (pos_ >= text_.size()) return false;
    size_t end = text_.find('\n', pos_);
    if (end == absl::string_view::npos) end = text_.size();
    *line = text_.substr(pos_, end - pos_);
    if (!line->empty() && line->back() == '\r') line->remove_suffix(1);
    pos_ = end + 1;
    ++line_number_;
    return true;
  }
  int64_t line_number() const { return line_number_; }
  size_t position() const { return pos_; }

 private:
  absl::string_view text_;
  size_t pos_ = 0;
  int64_t line_number_ = 0;
};

std::vector<absl::string_view> Tokens(absl::string_view line) {
  return absl::StrSplit(line, absl::ByAnyChar(" \t\f\v"), absl::SkipEmpty());
}

// `where()` names the line for the error message; it is built only on an error.
template <typename Where>
absl::Status ParseCoordinate(absl::string_view token, const Where& where, double* out) {
  if (!absl::SimpleAtod(token, out)) {
    return absl::InvalidArgumentError(absl::StrCat(where(), ": '", token, "' is not a number"));
  }
  if (!std::isfinite(*out)) {
    return absl::InvalidArgumentError(
        absl::StrCat(where(), ": coordinate '", token, "' is not finite (NaN or infinity)"));
  }
  return absl::OkStatus();
}

absl::Status CheckCount(int64_t count, const ReadLimits& limits, const std::string& source, const std::string& what) {
  if (count < 0 || count > limits.max_elements) {
    return Error(source,
                 absl::StrCat(what, " count ", count, " is outside the accepted range 0..", limits.max_elements));
  }
  return absl::OkStatus();
}

// ---------------------------------------------------------------- STL

absl::StatusOr<PolygonSoup> ParseBinaryStl(absl::string_view bytes, uint32_t count, const std::string& source,
                                           const StopToken& stop) {
  StopPoll poll(stop);
  PolygonSoup soup;
  soup.points.reserve(static_cast<size_t>(count) * 3);
  soup.polygon_indices.reserve(static_cast<size_t>(count) * 3);
  soup.polygon_offsets.reserve(static_cast<size_t>(count) + 1);
  const char* p = bytes.data() + 84;
  for (uint32_t t = 0; t < count; ++t, p += 50) {
    SP_RETURN_IF_ERROR(poll.Tick());
    int32_t ids[3];
    for (int k = 0; k < 3; ++k) {
      float xyz[3];
      std::memcpy(xyz, p + 12 + 12 * k, sizeof(xyz));  // STL is little-endian, as is x86-64
      for (int c = 0; c < 3; ++c) {
        if (!std::isfinite(xyz[c])) {
          return Error(source, absl::StrCat("triangle ", t, " vertex ", k,
                                            " has a coordinate that is not finite (NaN or "
                                            "infinity)"));
        }
      }
      ids[k] = static_cast<int32_t>(soup.points.size());
      soup.points.push_back({xyz[0], xyz[1], xyz[2]});
    }
    soup.AddPolygon(ids, ids + 3);
  }
  return soup;
}

absl::StatusOr<PolygonSoup> ParseAsciiStl(absl::string_view bytes, const std::string& source, const ReadLimits& limits,
                                          const StopToken& stop) {
  StopPoll poll(stop);
  PolygonSoup soup;
  LineReader lines(bytes);
  absl::string_view line;
  bool in_facet = false;
  std::vector<int32_t> loop;
  int64_t facet_line = 0;
  while (lines.Next(&line)) {
    SP_RETURN_IF_ERROR(poll.Tick());
    const auto tok = Tokens(line);
    if (tok.empty()) continue;
    auto where = [&] { return absl::StrCat(source, ": line ", lines.line_number()); };
    const std::string key = absl::AsciiStrToLower(tok[0]);
    if (key == "solid" || key == "endsolid" || key == "outer" || key == "endloop") continue;
    if (key == "facet") {
      if (in_facet) return absl::InvalidArgumentError(where() + ": 'facet' inside another facet");
      in_facet = true;
      facet_line = lines.line_number();
      loop.clear();
    } else if (key == "vertex") {
      if (!in_facet) return absl::InvalidArgumentError(where() + ": 'vertex' outside a facet");
      if (tok.size() != 4) {
        return absl::InvalidArgumentError(where() + ": 'vertex' needs exactly three coordinates");
      }
      Vec3 v;
      for (int c = 0; c < 3; ++c) SP_RETURN_IF_ERROR(ParseCoordinate(tok[1 + c], where, &v[c]));
      if (static_cast<int64_t>(soup.points.size()) >= limits.max_elements) {
        return absl::InvalidArgumentError(where() + ": more vertices than the accepted limit");
      }
      loop.push_back(static_cast<int32_t>(soup.points.size()));
      soup.points.push_back(v);
    } else if (key == "endfacet") {
      if (!in_facet) return absl::InvalidArgumentError(where() + ": 'endfacet' without 'facet'");
      if (loop.size() < 3) {
        return absl::InvalidArgumentError(absl::StrCat(source, ": facet starting on line ", facet_line, " has ",
                                                       loop.size(), " vertices; a polygon needs at least three"));
      }
      soup.AddPolygon(loop.data(), loop.data() + loop.size());
      in_facet = false;
    } else {
      return absl::InvalidArgumentError(absl::StrCat(where(), ": unexpected '", tok[0], "' in an ASCII STL"));
    }
  }
  if (in_facet) {
    return Error(source, absl::StrCat("file ends inside the facet starting on line ", facet_line, " (truncated?)"));
  }
  return soup;
}

absl::StatusOr<PolygonSoup> ParseStl(absl::string_view bytes, const std::string& source, const ReadLimits& limits,
                                     const StopToken& stop) {
  // A binary STL is recognised by its size (84 + 50 n), never by its first word: exporters
  // often start binary headers with "solid".
  if (bytes.size() >= 84) {
    uint32_t count = 0;
    std::memcpy(&count, bytes.data() + 80, 4);
    if (static_cast<uint64_t>(bytes.size()) == 84 + 50 * static_cast<uint64_t>(count)) {
      SP_RETURN_IF_ERROR(CheckCount(count, limits, source, "triangle"));
      return ParseBinaryStl(bytes, count, source, stop);
    }
  }
  const absl::string_view head = absl::StripLeadingAsciiWhitespace(bytes.substr(0, 512));
  const bool looks_ascii = absl::StartsWithIgnoreCase(head, "solid") &&
                           std::none_of(bytes.begin(), bytes.begin() + std::min<size_t>(bytes.size(), 4096),
                                        [](char c) { return c == '\0'; });
  if (looks_ascii) return ParseAsciiStl(bytes, source, limits, stop);
  if (bytes.size() < 84) {
    return Error(source, absl::StrCat("only ", bytes.size(),
                                      " bytes: too short for a binary STL (84-byte header) and "
                                      "not an ASCII STL"));
  }
  uint32_t count = 0;
  std::memcpy(&count, bytes.data() + 80, 4);
  return Error(source, absl::StrCat("truncated or corrupt binary STL: the header announces ", count, " triangles (",
                                    84 + 50 * static_cast<uint64_t>(count), " bytes) but the file has ", bytes.size(),
                                    " bytes"));
}

// ---------------------------------------------------------------- OBJ

absl::StatusOr<PolygonSoup> ParseObj(absl::string_view bytes, const std::string& source, const ReadLimits& limits,
                                     const StopToken& stop) {
  StopPoll poll(stop);
  PolygonSoup soup;
  LineReader lines(bytes);
  absl::string_view line;
  std::vector<int32_t> poly;
  while (lines.Next(&line)) {
    SP_RETURN_IF_ERROR(poll.Tick());
    const size_t hash = line.find('#');
    if (hash != absl::string_view::npos) line = line.substr(0, hash);
    const auto tok = Tokens(line);
    if (tok.empty()) continue;
    auto where = [&] { return absl::StrCat(source, ": line ", lines.line_number()); };
    if (tok[0] == "v") {
      if (tok.size() < 4) return absl::InvalidArgumentError(where() + ": 'v' needs three coordinates");
      Vec3 v;
      for (int c = 0; c < 3; ++c) SP_RETURN_IF_ERROR(ParseCoordinate(tok[1 + c], where, &v[c]));
      if (static_cast<int64_t>(soup.points.size()) >= limits.max_elements) {
        return absl::InvalidArgumentError(where() + ": more vertices than the accepted limit");
      }
      soup.points.push_back(v);
    } else if (tok[0] == "f") {
      poly.clear();
      for (size_t k = 1; k < tok.size(); ++k) {
        const absl::string_view first = tok[k].substr(0, tok[k].find('/'));
        int64_t index = 0;
        if (!absl::SimpleAtoi(first, &index) || index == 0) {
          return absl::InvalidArgumentError(
              absl::StrCat(where(), ": face corner '", tok[k], "' is not a vertex index"));
        }
        const int64_t n = static_cast<int64_t>(soup.points.size());
        const int64_t zero_based = index > 0 ? index - 1 : n + index;  // negative: relative
        if (zero_based < 0 || zero_based >= n) {
          return absl::InvalidArgumentError(
              absl::StrCat(where(), ": vertex index ", index, " is out of range (", n, " vertices defined so far)"));
        }
        poly.push_back(static_cast<int32_t>(zero_based));
      }
      if (poly.size() < 3) {
        return absl::InvalidArgumentError(
            absl::StrCat(where(), ": face has ", poly.size(), " vertices; a polygon needs at least three"));
      }
      if (soup.polygon_count() >= limits.max_elements) {
        return absl::InvalidArgumentError(where() + ": more faces than the accepted limit");
      }
      soup.AddPolygon(poly.data(), poly.data() + poly.size());
    }
    // Texture coordinates, normals, groups, materials, lines and points carry no faces.
  }
  return soup;
}

// ---------------------------------------------------------------- OFF

absl::StatusOr<PolygonSoup> ParseOff(absl::string_view bytes, const std::string& source, const ReadLimits& limits,
                                     const StopToken& stop) {
  StopPoll poll(stop);
  LineReader lines(bytes);
  absl::string_view line;
  // Data lines with comments removed and blank lines skipped.
  auto next_tokens = [&](std::vector<absl::string_view>* tok) {
    while (lines.Next(&line)) {
      const size_t hash = line.find('#');
      if (hash != absl::string_view::npos) line = line.substr(0, hash);
      *tok = Tokens(line);
      if (!tok->empty()) return true;
    }
    return false;
  };
  std::vector<absl::string_view> tok;
  if (!next_tokens(&tok) || !absl::EndsWith(tok[0], "OFF")) {
    return Error(source, "missing the 'OFF' header on the first line");
  }
  if (tok[0].size() > 3 && tok[0].find('n') != absl::string_view::npos) {
    return Error(source, absl::StrCat("'", tok[0], "' (higher-dimensional OFF) is not supported"));
  }
  tok.erase(tok.begin());
  if (tok.empty() && !next_tokens(&tok)) return Error(source, "missing the vertex and face counts");
  int64_t nv = 0, nf = 0;
  if (tok.size() < 2 || !absl::SimpleAtoi(tok[0], &nv) || !absl::SimpleAtoi(tok[1], &nf)) {
    return Error(source, absl::StrCat("line ", lines.line_number(), ": expected 'vertex_count face_count edge_count'"));
  }
  SP_RETURN_IF_ERROR(CheckCount(nv, limits, source, "vertex"));
  SP_RETURN_IF_ERROR(CheckCount(nf, limits, source, "face"));
  PolygonSoup soup;
  soup.points.reserve(static_cast<size_t>(std::min<int64_t>(nv, 1 << 20)));
  for (int64_t i = 0; i < nv; ++i) {
    SP_RETURN_IF_ERROR(poll.Tick());
    if (!next_tokens(&tok)) {
      return Error(source, absl::StrCat("file ends after ", i, " of ", nv, " vertices (truncated?)"));
    }
    auto where = [&] { return absl::StrCat(source, ": line ", lines.line_number(), " (vertex ", i, ")"); };
    if (tok.size() < 3) return absl::InvalidArgumentError(where() + ": needs three coordinates");
    Vec3 v;
    for (int c = 0; c < 3; ++c) SP_RETURN_IF_ERROR(ParseCoordinate(tok[c], where, &v[c]));
    soup.points.push_back(v);
  }
  std::vector<int32_t> poly;
  for (int64_t f = 0; f < nf; ++f) {
    SP_RETURN_IF_ERROR(poll.Tick());
    if (!next_tokens(&tok)) {
      return Error(source, absl::StrCat("file ends after ", f, " of ", nf, " faces (truncated?)"));
    }
    auto where = [&] { return absl::StrCat(source, ": line ", lines.line_number(), " (face ", f, ")"); };
    int64_t k = 0;
    if (!absl::SimpleAtoi(tok[0], &k) || k < 0) {
      return absl::InvalidArgumentError(where() + ": expected the corner count first");
    }
    if (k < 3) {
      return absl::InvalidArgumentError(
          absl::StrCat(where(), ": face has ", k, " vertices; a polygon needs at least three"));
    }
    if (static_cast<int64_t>(tok.size()) < 1 + k) {
      return absl::InvalidArgumentError(
          absl::StrCat(where(), ": announces ", k, " corners but lists ", tok.size() - 1));
    }
    poly.clear();
    for (int64_t c = 0; c < k; ++c) {
      int64_t index = 0;
      if (!absl::SimpleAtoi(tok[1 + c], &index) || index < 0 || index >= nv) {
        return absl::InvalidArgumentError(
            absl::StrCat(where(), ": vertex index '", tok[1 + c], "' is out of range (", nv, " vertices)"));
      }
      poly.push_back(static_cast<int32_t>(index));
    }
    soup.AddPolygon(poly.data(), poly.data() + poly.size());
  }
  return soup;
}

// ---------------------------------------------------------------- PLY

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

bool PlyTypeFromName(absl::string_view name, PlyType* type) {
  static const std::pair<const char*, PlyType> kNames[] = {
      {"char", PlyType::kInt8},      {"int8", PlyType::kInt8},       {"uchar", PlyType::kUint8},
      {"uint8", PlyType::kUint8},    {"short", PlyType::kInt16},     {"int16", PlyType::kInt16},
      {"ushort", PlyType::kUint16},  {"uint16", PlyType::kUint16},   {"int", PlyType::kInt32},
      {"int32", PlyType::kInt32},    {"uint", PlyType::kUint32},     {"uint32", PlyType::kUint32},
      {"float", PlyType::kFloat32},  {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64},
      {"float64", PlyType::kFloat64}};
  for (const auto& [n, t] : kNames) {
    if (name == n) {
      *type = t;
      return true;
    }
  }
  return false;
}

int PlyTypeSize(PlyType t) {
  switch (t) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 1;
}

struct PlyProperty {
  std::string name;
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;
  PlyType value_type = PlyType::kFloat32;
};

struct PlyElement {
  std::string name;
  int64_t count = 0;
  std::vector<PlyProperty> properties;
};

// Reads PLY values from either an ASCII token stream or a binary buffer.
class PlyValueSource {
 public:
  PlyValueSource(absl::string_view body, bool ascii, bool big_endian)
      : body_(body), ascii_(ascii), big_endian_(big_endian) {}

  // False at end of data or on a malformed ASCII token.
  bool Read(PlyType type, double* out) {
    if (ascii_) {
      absl::string_view token;
      if (!NextToken(&token)) return false;
      if (type == PlyType::kFloat32 || type == PlyType::kFloat64) return absl::SimpleAtod(token, out);
      int64_t v = 0;
      if (!absl::SimpleAtoi(token, &v)) return false;
      *out = static_cast<double>(v);
      return true;
    }
    const int size = PlyTypeSize(type);
    if (pos_ + size > body_.size()) return false;
    unsigned char raw[8];
    std::memcpy(raw, body_.data() + pos_, size);
    pos_ += size;
    if (big_endian_) std::reverse(raw, raw + size);
    switch (type) {
      case PlyType::kInt8:
        *out = static_cast<int8_t>(raw[0]);
        break;
      case PlyType::kUint8:
        *out = raw[0];
        break;
      case PlyType::kInt16: {
        int16_t v;
        std::memcpy(&v, raw, 2);
        *out = v;
        break;
      }
      case PlyType::kUint16: {
        uint16_t v;
        std::memcpy(&v, raw, 2);
        *out = v;
        break;
      }
      case PlyType::kInt32: {
        int32_t v;
        std::memcpy(&v, raw, 4);
        *out = v;
        break;
      }
      case PlyType::kUint32: {
        uint32_t v;
        std::memcpy(&v, raw, 4);
        *out = v;
        break;
      }
      case PlyType::kFloat32: {
        float v;
        std::memcpy(&v, raw, 4);
        *out = v;
        break;
      }
      case PlyType::kFloat64: {
        double v;
        std::memcpy(&v, raw, 8);
        *out = v;
        break;
      }
    }
    return true;
  }
  size_t remaining_bytes() const { return body_.size() - pos_; }
  bool ascii() const { return ascii_; }

 private:
  bool NextToken(absl::string_view* token) {
    while (pos_ < body_.size() && absl::ascii_isspace(static_cast<unsigned char>(body_[pos_]))) ++pos_;
    if (pos_ >= body_.size()) return false;
    const size_t start = pos_;
    while (pos_ < body_.size() && !absl::ascii_isspace(static_cast<unsigned char>(body_[pos_]))) ++pos_;
    *token = body_.substr(start, pos_ - start);
    return true;
  }

  absl::string_view body_;
  bool ascii_;
  bool big_endian_;
  size_t pos_ = 0;
};

absl::StatusOr<PolygonSoup> ParsePly(absl::string_view bytes, const std::string& source, const ReadLimits& limits,
                                     const StopToken& stop) {
  StopPoll poll(stop);
  LineReader lines(bytes);
  absl::string_view line;
  if (!lines.Next(&line) || absl::StripAsciiWhitespace(line) != "ply") {
    return Error(source, "missing the 'ply' magic on the first line");
  }
  bool ascii = false, big_endian = false, have_format = false, have_end = false;
  std::vector<PlyElement> elements;
  while (lines.Next(&line)) {
    const auto tok = Tokens(line);
    if (tok.empty()) continue;
    const std::string where = absl::StrCat(source, ": header line ", lines.line_number());
    if (tok[0] == "format") {
      if (tok.size() < 2) return absl::InvalidArgumentError(where + ": incomplete 'format'");
      if (tok[1] == "ascii") {
        ascii = true;
      } else if (tok[1] == "binary_little_endian") {
        big_endian = false;
      } else if (tok[1] == "binary_big_endian") {
        big_endian = true;
      } else {
        return absl::InvalidArgumentError(absl::StrCat(where, ": unknown format '", tok[1], "'"));
      }
      have_format = true;
    } else if (tok[0] == "element") {
      PlyElement e;
      if (tok.size() != 3 || !absl::SimpleAtoi(tok[2], &e.count)) {
        return absl::InvalidArgumentError(where + ": expected 'element NAME COUNT'");
      }
      e.name = std::string(tok[1]);
      SP_RETURN_IF_ERROR(CheckCount(e.count, limits, source, absl::StrCat("element '", e.name, "'")));
      elements.push_back(std::move(e));
    } else if (tok[0] == "property") {
      if (elements.empty()) return absl::InvalidArgumentError(where + ": property before any element");
      PlyProperty p;
      bool ok = false;
      if (tok.size() == 5 && tok[1] == "list") {
        p.is_list = true;
        ok = PlyTypeFromName(tok[2], &p.count_type) && PlyTypeFromName(tok[3], &p.value_type);
        p.name = std::string(tok[4]);
      } else if (tok.size() == 3) {
        ok = PlyTypeFromName(tok[1], &p.value_type);
        p.name = std::string(tok[2]);
      }
      if (!ok) return absl::InvalidArgumentError(absl::StrCat(where, ": malformed property '", line, "'"));
      elements.back().properties.push_back(std::move(p));
    } else if (tok[0] == "end_header") {
      have_end = true;
      break;
    }
    // comment, obj_info: ignored.
  }
  if (!have_end) return Error(source, "the header has no 'end_header' line");
  if (!have_format) return Error(source, "the header has no 'format' line");
  PlyValueSource values(bytes.substr(lines.position() > bytes.size() ? bytes.size() : lines.position()), ascii,
                        big_endian);

  PolygonSoup soup;
  int64_t vertex_base_count = -1;
  std::vector<int32_t> poly;
  for (const PlyElement& e : elements) {
    // A binary element whose fixed-size part alone exceeds the data is truncated: say so before
    // allocating anything for it.
    if (!values.ascii()) {
      int64_t min_size = 0;
      for (const auto& p : e.properties) min_size += PlyTypeSize(p.is_list ? p.count_type : p.value_type);
      if (min_size > 0 && e.count > static_cast<int64_t>(values.remaining_bytes()) / min_size) {
        return Error(source, absl::StrCat("element '", e.name, "' announces ", e.count,
                                          " entries but the file is too short for them (truncated?)"));
      }
    }
    int xyz_index[3] = {-1, -1, -1};
    int face_list = -1;
    for (size_t k = 0; k < e.properties.size(); ++k) {
      const auto& p = e.properties[k];
      if (!p.is_list && (p.name == "x" || p.name == "y" || p.name == "z")) xyz_index[p.name[0] - 'x'] = k;
      if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index")) face_list = k;
    }
    const bool is_vertex = e.name == "vertex";
    const bool is_face = e.name == "face";
    if (is_vertex && (xyz_index[0] < 0 || xyz_index[1] < 0 || xyz_index[2] < 0)) {
      return Error(source, "element 'vertex' lacks one of the properties x, y, z");
    }
    if (is_face && face_list < 0) {
      return Error(source, "element 'face' has no list property 'vertex_indices'");
    }
    // Every entry takes at least a byte, so the data left bounds what a lying header can reserve.
    const size_t plausible = static_cast<size_t>(
        std::min<int64_t>({e.count, int64_t{1} << 22, static_cast<int64_t>(values.remaining_bytes())}));
    if (is_vertex) {
      soup.points.reserve(plausible);
      vertex_base_count = e.count;
    }
    if (is_face) {
      // Triangles, the usual case: no growth copies of the index arrays.
      soup.polygon_offsets.reserve(soup.polygon_offsets.size() + plausible);
      soup.polygon_indices.reserve(soup.polygon_indices.size() + 3 * plausible);
    }
    for (int64_t i = 0; i < e.count; ++i) {
      SP_RETURN_IF_ERROR(poll.Tick());
      Vec3 v;
      poly.clear();
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const auto& p = e.properties[k];
        // Built only for an error message: per value it cost more than the parsing.
        auto where = [&] { return absl::StrCat(source, ": element '", e.name, "' ", i, " property '", p.name, "'"); };
        double value = 0;
        if (!values.Read(p.is_list ? p.count_type : p.value_type, &value)) {
          return absl::InvalidArgumentError(where() + ": missing or malformed value (truncated?)");
        }
        if (!p.is_list) {
          if (is_vertex) {
            for (int c = 0; c < 3; ++c) {
              if (xyz_index[c] == static_cast<int>(k)) {
                if (!std::isfinite(value)) {
                  return absl::InvalidArgumentError(where() + ": coordinate is not finite (NaN or infinity)");
                }
                v[c] = value;
              }
            }
          }
          continue;
        }
        // Checked before the conversion: a float count type can hold NaN, infinity or 1e30.
        if (!(value >= 0.0) || value > static_cast<double>(limits.max_elements) || value != std::floor(value)) {
          return absl::InvalidArgumentError(absl::StrCat(where(), ": bad list length ", value));
        }
        const int64_t n = static_cast<int64_t>(value);
        for (int64_t j = 0; j < n; ++j) {
          double item = 0;
          if (!values.Read(p.value_type, &item)) {
            return absl::InvalidArgumentError(where() + ": list ends early (truncated?)");
          }
          if (!is_face || static_cast<int>(k) != face_list) continue;
          const int64_t vertex_count = std::max<int64_t>(vertex_base_count, 0);
          if (item < 0 || item >= static_cast<double>(vertex_count) || item != std::floor(item)) {
            return absl::InvalidArgumentError(absl::StrCat(source, ": face ", i, ": vertex index ", item,
                                                           " is out of range (", vertex_count, " vertices)"));
          }
          poly.push_back(static_cast<int32_t>(item));
        }
        if (is_face && static_cast<int>(k) == face_list && n < 3) {
          return absl::InvalidArgumentError(
              absl::StrCat(source, ": face ", i, " has ", n, " vertices; a polygon needs at least three"));
        }
      }
      if (is_vertex) soup.points.push_back(v);
      if (is_face) soup.AddPolygon(poly.data(), poly.data() + poly.size());
    }
  }
  return soup;
}

}  // namespace

const char* MeshFormatName(MeshFormat format) {
  switch (format) {
    case MeshFormat::kStl:
      return "stl";
    case MeshFormat::kObj:
      return "obj";
    case MeshFormat::kPly:
      return "ply";
    case MeshFormat::kOff:
      return "off";
    case MeshFormat::kStep:
      return "step";
    case MeshFormat::k3mf:
      return "3mf";
  }
  return "?";
}

bool IsCadFormat(MeshFormat format) { return format == MeshFormat::kStep || format == MeshFormat::k3mf; }

absl::StatusOr<MeshFormat> MeshFormatFromName(absl::string_view name) {
  const std::string lower = absl::AsciiStrToLower(name);
  if (lower == "stl") return MeshFormat::kStl;
  if (lower == "obj") return MeshFormat::kObj;
  if (lower == "ply") return MeshFormat::kPly;
  if (lower == "off") return MeshFormat::kOff;
  if (lower == "step" || lower == "stp") return MeshFormat::kStep;
  if (lower == "3mf") return MeshFormat::k3mf;
  return absl::InvalidArgumentError(
      absl::StrCat("unknown mesh format '", name, "' (expected stl, obj, ply, off, step, stp or 3mf)"));
}

absl::StatusOr<MeshFormat> MeshFormatFromPath(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  const size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": no file extension (expected .stl, .obj, .ply, .off, .step, .stp or .3mf)"));
  }
  auto format = MeshFormatFromName(path.substr(dot + 1));
  if (!format.ok()) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": unknown extension '", path.substr(dot),
                                                   "' (expected .stl, .obj, .ply, .off, .step, .stp or .3mf)"));
  }
  return format;
}

absl::StatusOr<PolygonSoup> ParsePolygonSoup(absl::string_view bytes, MeshFormat format, const std::string& source_name,
                                             const ReadLimits& limits, const StopToken& stop) {
  if (bytes.empty()) return Error(source_name, "the file is empty");
  switch (format) {
    case MeshFormat::kStl:
      return ParseStl(bytes, source_name, limits, stop);
    case MeshFormat::kObj:
      return ParseObj(bytes, source_name, limits, stop);
    case MeshFormat::kPly:
      return ParsePly(bytes, source_name, limits, stop);
    case MeshFormat::kOff:
      return ParseOff(bytes, source_name, limits, stop);
    case MeshFormat::kStep:
    case MeshFormat::k3mf:
      return Error(source_name, absl::StrCat(MeshFormatName(format), " is a CAD format, read by core/cad (LoadPart)"));
  }
  return Error(source_name, "unknown format");
}

absl::StatusOr<std::string> ReadFileBytes(const std::string& path) {
  struct stat info;
  if (::stat(path.c_str(), &info) != 0) {
    if (errno == ENOENT) return absl::NotFoundError(absl::StrCat(path, ": no such file"));
    return absl::InvalidArgumentError(absl::StrCat(path, ": cannot open: ", std::strerror(errno)));
  }
  if (!S_ISREG(info.st_mode)) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": not a regular file"));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": cannot open: ", std::strerror(errno)));
  }
  std::string bytes(static_cast<size_t>(info.st_size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (in.gcount() != static_cast<std::streamsize>(bytes.size())) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": read error"));
  }
  return bytes;
}

}  // namespace sp
