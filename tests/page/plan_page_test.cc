// The HTML plan page read back: the embedded data decodes to the mesh and plan it was made from,
// hostile text cannot break out of its element, bad plans are errors naming the field, and a
// 100k-face page stays well under 16 MB. What the browser makes of the page:
// tests/page/plan_page_browser_test.mjs.
#include "core/render/page/plan_page.h"

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "core/common/angles.h"
#include "core/mesh/part_generators.h"
#include "core/render/page/base64.h"
#include "core/render/plan_render.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/common/run_command.h"

namespace sp {
namespace {

using ::testing::HasSubstr;

// A byte-at-a-time reference decoder: the alphabet's position of each character.
std::string ReferenceDecode(const std::string& text) {
  const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string bits;
  for (char c : text) {
    if (c == '=') break;
    const size_t v = alphabet.find(c);
    for (int b = 5; b >= 0; --b) bits += ((v >> b) & 1) ? '1' : '0';
  }
  std::string out;
  for (size_t i = 0; i + 8 <= bits.size(); i += 8) out += static_cast<char>(std::stoi(bits.substr(i, 8), nullptr, 2));
  return out;
}

TEST(Base64, Rfc4648Vectors) {
  const std::vector<std::pair<std::string, std::string>> vectors = {{"", ""},
                                                                    {"f", "Zg=="},
                                                                    {"fo", "Zm8="},
                                                                    {"foo", "Zm9v"},
                                                                    {"foob", "Zm9vYg=="},
                                                                    {"fooba", "Zm9vYmE="},
                                                                    {"foobar", "Zm9vYmFy"}};
  for (const auto& [plain, encoded] : vectors) {
    EXPECT_EQ(Base64Encode(plain.data(), plain.size()), encoded);
    EXPECT_EQ(*Base64Decode(encoded), plain);
  }
}

TEST(Base64, RandomBytesRoundTripAndMatchTheReference) {
  std::mt19937 rng(7);
  for (size_t n = 0; n < 200; ++n) {
    std::string bytes(n, '\0');
    for (char& c : bytes) c = static_cast<char>(rng() & 255);
    const std::string text = Base64Encode(bytes.data(), bytes.size());
    EXPECT_EQ(text.size(), (n + 2) / 3 * 4);
    EXPECT_EQ(ReferenceDecode(text), bytes) << n;
    EXPECT_EQ(*Base64Decode(text), bytes) << n;
  }
}

TEST(Base64, MalformedTextIsInvalidArgument) {
  for (const char* bad : {"Zg=", "Zm9v!A==", "Zg==Zg==", "Z===", "Zm=v"}) {
    EXPECT_EQ(Base64Decode(bad).status().code(), absl::StatusCode::kInvalidArgument) << bad;
  }
}

#ifdef SP_HAVE_THREE_JS

// Faces of an icosphere split by the sign of their normal's z: setup 0 (+Z) above, setup 1 (-Z)
// below, with a few unassigned (some of them unreachable) and invalid faces.
struct Fixture {
  TriangleMesh mesh;
  SetupPlan plan;
};

Fixture SpherePlan(int subdivisions, Vec3 offset) {
  Fixture f;
  f.mesh = Icosphere(2.0, subdivisions);
  for (Vec3& v : f.mesh.vertices) v = v + offset;
  f.plan.setups.resize(2);
  f.plan.setups[0].direction = {0, 0, 1};
  f.plan.setups[0].rotation = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  f.plan.setups[1].direction = {0, 0, -1};
  f.plan.setups[1].rotation = {1, 0, 0, 0, -1, 0, 0, 0, -1};
  for (size_t i = 0; i < f.mesh.faces.size(); ++i) {
    const auto face = static_cast<int32_t>(i);
    int32_t s = FaceNormal(f.mesh, face).z >= 0 ? 0 : 1;
    if (i % 17 == 3) s = kUnassignedFace;
    if (i % 34 == 3) f.plan.unreachable_faces.push_back(face);
    if (i % 29 == 5) s = kInvalidFace;
    f.plan.face_setup.push_back(s);
    f.plan.setups[s < 0 ? 0 : s].face_count += s >= 0;
  }
  f.plan.coverage = 0.9;
  f.plan.served_quality = 12.5;
  return f;
}

// The JSON inside <script type="application/json" id="plan-data">.
nlohmann::json PageData(const std::string& page) {
  const std::string open = "<script type=\"application/json\" id=\"plan-data\">";
  const size_t start = page.find(open);
  EXPECT_NE(start, std::string::npos);
  const size_t end = page.find("</script>", start);
  return nlohmann::json::parse(page.substr(start + open.size(), end - start - open.size()));
}

template <typename T>
std::vector<T> Decode(const nlohmann::json& text) {
  const std::string bytes = *Base64Decode(text.get<std::string>());
  EXPECT_EQ(bytes.size() % sizeof(T), 0u);
  std::vector<T> out(bytes.size() / sizeof(T));
  if (!bytes.empty()) std::memcpy(out.data(), bytes.data(), bytes.size());  // an empty array is valid
  return out;
}

TEST(PlanPage, DataDecodesToTheMeshAndPlan) {
  const Vec3 offset{1000.25, -20, 3};
  const Fixture f = SpherePlan(2, offset);
  ASSERT_TRUE(PlanPageAvailable());
  PlanPageOptions options;
  options.title = "sphere.stl";
  options.tool_radius = 0.5;
  const std::string page = *PlanPageHtml(f.mesh, f.plan, options);
  const nlohmann::json data = PageData(page);
  ASSERT_EQ(data["face_count"], f.mesh.faces.size());
  ASSERT_EQ(data["vertex_count"], f.mesh.vertices.size());
  // The sphere is centred on `offset`: positions travel relative to the box centre.
  const Vec3 origin{data["origin"][0], data["origin"][1], data["origin"][2]};
  EXPECT_NEAR(Norm(origin - offset), 0.0, 1e-9);
  const auto positions = Decode<float>(data["positions_f32"]);
  ASSERT_EQ(positions.size(), 3 * f.mesh.vertices.size());
  for (size_t v = 0; v < f.mesh.vertices.size(); ++v) {
    const Vec3 p = f.mesh.vertices[v] - origin;
    EXPECT_EQ(positions[3 * v], static_cast<float>(p.x));
    EXPECT_EQ(positions[3 * v + 1], static_cast<float>(p.y));
    EXPECT_EQ(positions[3 * v + 2], static_cast<float>(p.z));
  }
  const auto indices = Decode<uint32_t>(data["indices_u32"]);
  ASSERT_EQ(indices.size(), 3 * f.mesh.faces.size());
  for (size_t i = 0; i < f.mesh.faces.size(); ++i) {
    for (int c = 0; c < 3; ++c) EXPECT_EQ(indices[3 * i + c], static_cast<uint32_t>(f.mesh.faces[i][c]));
  }
  const auto face_setup = Decode<int8_t>(data["face_setup_i8"]);
  ASSERT_EQ(face_setup.size(), f.plan.face_setup.size());
  for (size_t i = 0; i < face_setup.size(); ++i) EXPECT_EQ(face_setup[i], f.plan.face_setup[i]) << i;
  const auto unreachable = Decode<uint32_t>(data["unreachable_u32"]);
  EXPECT_EQ(std::vector<int32_t>(unreachable.begin(), unreachable.end()), f.plan.unreachable_faces);

  ASSERT_EQ(data["setups"].size(), 2u);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(data["setups"][k]["face_count"], f.plan.setups[k].face_count);
    EXPECT_EQ(data["setups"][k]["rotation_to_z"].get<std::vector<double>>(),
              std::vector<double>(f.plan.setups[k].rotation.begin(), f.plan.setups[k].rotation.end()));
    const Rgb c = SetupColor(k);
    EXPECT_EQ(data["colors"]["setups"][k], nlohmann::json({c[0], c[1], c[2]}));
  }
  EXPECT_EQ(data["summary"]["coverage"], 0.9);
  EXPECT_EQ(data["summary"]["served_quality"], 12.5);
  EXPECT_EQ(data["summary"]["tool_radius"], 0.5);
  EXPECT_EQ(data["title"], "sphere.stl");
  EXPECT_FALSE(data.contains("cad_face_i32"));
  EXPECT_FALSE(data.contains("face_scallop_f32"));
  EXPECT_TRUE(data["alternatives"].empty());
  // Nothing the page would load: the only scripts are the three inline ones.
  size_t scripts = 0;
  for (size_t at = page.find("<script"); at != std::string::npos; at = page.find("<script", at + 1)) ++scripts;
  EXPECT_EQ(scripts, 3u);
  EXPECT_EQ(page.find("<link"), std::string::npos);
  EXPECT_EQ(page.find("src="), std::string::npos);
  EXPECT_NE(page.find("REVISION = '185'"), std::string::npos);  // the three.js web/package-lock.json pins
}

TEST(PlanPage, SameInputSameBytes) {
  const Fixture f = SpherePlan(1, {0, 0, 0});
  EXPECT_EQ(*PlanPageHtml(f.mesh, f.plan), *PlanPageHtml(f.mesh, f.plan));
}

TEST(PlanPage, CadFacesAndScallopsTravelWhenPresent) {
  Fixture f = SpherePlan(1, {0, 0, 0});
  PlanPageOptions options;
  options.stepover = 0.1;
  for (size_t i = 0; i < f.mesh.faces.size(); ++i) {
    options.triangle_cad_face.push_back(static_cast<int32_t>(i / 4 + 1));
    f.plan.face_scallop_height.push_back(0.001 * static_cast<double>(i));
  }
  const nlohmann::json data = PageData(*PlanPageHtml(f.mesh, f.plan, options));
  EXPECT_EQ(Decode<int32_t>(data["cad_face_i32"]), options.triangle_cad_face);
  const auto scallop = Decode<float>(data["face_scallop_f32"]);
  ASSERT_EQ(scallop.size(), f.mesh.faces.size());
  for (size_t i = 0; i < scallop.size(); ++i) EXPECT_EQ(scallop[i], static_cast<float>(0.001 * static_cast<double>(i)));
  EXPECT_EQ(data["summary"]["stepover"], 0.1);
}

TEST(PlanPage, HostileTextStaysInsideItsElement) {
  Fixture f = SpherePlan(1, {0, 0, 0});
  f.plan.mhp_note = "</script><script>alert(1)</script>";
  PlanPageOptions options;
  options.title = "a<b>&\"c\"'\xff.stl";  // also invalid UTF-8
  const auto page = PlanPageHtml(f.mesh, f.plan, options);
  ASSERT_TRUE(page.ok()) << page.status();
  EXPECT_EQ(page->find("<script>alert"), std::string::npos);
  EXPECT_EQ(page->find("a<b>"), std::string::npos);
  EXPECT_NE(page->find("a&lt;b&gt;&amp;&quot;c&quot;&#39;"), std::string::npos);
  const nlohmann::json data = PageData(*page);
  EXPECT_EQ(data["summary"]["mhp_note"], f.plan.mhp_note);
  EXPECT_EQ(data["title"], "a<b>&\"c\"'\xef\xbf\xbd.stl");  // U+FFFD for the bad byte
}

TEST(PlanPage, InconsistentPlansAreInvalidArgumentNamingTheField) {
  const Fixture good = SpherePlan(1, {0, 0, 0});
  auto expect_error = [](const TriangleMesh& mesh, const SetupPlan& plan, const PlanPageOptions& options,
                         const std::string& text) {
    const auto page = PlanPageHtml(mesh, plan, options);
    EXPECT_EQ(page.status().code(), absl::StatusCode::kInvalidArgument) << text;
    EXPECT_THAT(std::string(page.status().message()), HasSubstr(text));
  };
  Fixture f = good;
  f.plan.face_setup.pop_back();
  expect_error(f.mesh, f.plan, {}, "plan.face_setup has 79 entries, the mesh 80 faces");
  f = good;
  f.plan.face_setup[7] = 2;
  expect_error(f.mesh, f.plan, {}, "face 7 has setup 2 (the plan has 2 setups)");
  f.plan.face_setup[7] = -3;
  expect_error(f.mesh, f.plan, {}, "face 7 has setup -3");
  f = good;
  f.plan.unreachable_faces.push_back(80);
  expect_error(f.mesh, f.plan, {}, "unreachable face 80 is out of range");
  PlanPageOptions cad;
  cad.triangle_cad_face = {1, 2};
  expect_error(good.mesh, good.plan, cad, "triangle_cad_face has 2 entries");
  f = good;
  f.plan.setups.resize(128);
  expect_error(f.mesh, f.plan, {}, "128 setups, at most 127");
}

TEST(PlanPage, HundredThousandFacesStayWellUnderSixteenMegabytes) {
  TriangleMesh mesh = Torus(10, 3, 250, 200);
  ASSERT_EQ(mesh.faces.size(), 100000u);
  SetupPlan plan;
  plan.setups.resize(2);
  for (size_t i = 0; i < mesh.faces.size(); ++i) plan.face_setup.push_back(static_cast<int32_t>(i % 3) - 1);
  const auto page = PlanPageHtml(mesh, plan);
  ASSERT_TRUE(page.ok()) << page.status();
  std::printf("100k-face page: %zu bytes\n", page->size());
  EXPECT_LT(page->size(), 8u << 20);
  EXPECT_EQ(PageData(*page)["face_count"], 100000);
}

// The ranked alternatives travel with their spindle rotations and nearest axes; the one equal to
// the plan is marked, so the page shows the plan for it.
TEST(PlanPage, AlternativesTravelWithRotationsAndAxisAngles) {
  Fixture f = SpherePlan(1, {0, 0, 0});
  f.plan.setups[0].nearest_axis = "+Z";
  f.plan.setups[0].axis_angle = 0.0;
  f.plan.setups[1].nearest_axis = "-Z";
  f.plan.setups[1].axis_angle = 0.0;
  PlanAlternative same;
  same.directions = {f.plan.setups[0].direction, f.plan.setups[1].direction};
  same.nearest_axes = {"+Z", "-Z"};
  same.axis_angles = {0.0, 0.0};
  same.coverage = 0.9;
  same.served_quality = 12.5;
  PlanAlternative other;
  const Vec3 tilted = Normalized(Vec3{0.1, 0, 1});
  other.directions = {tilted, Vec3{1, 0, 0}};
  other.nearest_axes = {"+Z", "+X"};
  other.axis_angles = {std::atan(0.1), 0.0};
  other.coverage = 0.8;
  other.served_quality = 11;
  f.plan.alternatives = {same, other};
  const nlohmann::json data = PageData(*PlanPageHtml(f.mesh, f.plan));
  EXPECT_EQ(data["setups"][1]["nearest_axis"], "-Z");
  EXPECT_EQ(data["setups"][1]["axis_angle_deg"], 0.0);
  ASSERT_EQ(data["alternatives"].size(), 2u);
  EXPECT_TRUE(data["alternatives"][0]["is_plan"]);
  EXPECT_FALSE(data["alternatives"][1]["is_plan"]);
  const nlohmann::json& alt = data["alternatives"][1];
  EXPECT_EQ(alt["summary"]["coverage"], 0.8);
  EXPECT_EQ(alt["summary"]["served_quality"], 11);
  ASSERT_EQ(alt["setups"].size(), 2u);
  EXPECT_EQ(alt["setups"][1]["nearest_axis"], "+X");
  EXPECT_NEAR(alt["setups"][0]["axis_angle_deg"].get<double>(), std::atan(0.1) * kRadToDeg, 1e-12);
  // The rotation turns the alternative's direction to +Z, as Setup::rotation does for the plan.
  const auto r = alt["setups"][0]["rotation_to_z"].get<std::vector<double>>();
  ASSERT_EQ(r.size(), 9u);
  EXPECT_NEAR(r[0] * tilted.x + r[1] * tilted.y + r[2] * tilted.z, 0.0, 1e-12);
  EXPECT_NEAR(r[3] * tilted.x + r[4] * tilted.y + r[5] * tilted.z, 0.0, 1e-12);
  EXPECT_NEAR(r[6] * tilted.x + r[7] * tilted.y + r[8] * tilted.z, 1.0, 1e-12);
}

// `plan --html` carries the plan `--json` reports: the same face setups, counts and scallops.
TEST(PlanPage, CliPageCarriesTheJsonPlan) {
  const std::string cli = SP_CLI_PATH, dir = SP_BINARY_DIR;
  const std::string part = dir + "/page_cli_overhang.stl", json = dir + "/page_cli.json", html = dir + "/page_cli.html";
  ASSERT_EQ(testing::RunCommand(cli + " generate overhang " + part).exit_code, 0);
  const auto run =
      testing::RunCommand(cli + " plan " + part + " --tool-radius 1 --stepover 0.5 --json " + json + " --html " + html);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto plan = nlohmann::json::parse(testing::ReadWholeFile(json));
  const nlohmann::json data = PageData(testing::ReadWholeFile(html));
  EXPECT_EQ(data["title"], part);
  EXPECT_EQ(data["face_count"], plan["face_setup"].size());
  const auto face_setup = Decode<int8_t>(data["face_setup_i8"]);
  EXPECT_EQ(std::vector<int32_t>(face_setup.begin(), face_setup.end()), plan["face_setup"].get<std::vector<int32_t>>());
  EXPECT_EQ(Decode<uint32_t>(data["unreachable_u32"]).size(), plan["unreachable_faces"].size());
  ASSERT_EQ(data["setups"].size(), plan["setups"].size());
  for (size_t k = 0; k < plan["setups"].size(); ++k) {
    EXPECT_EQ(data["setups"][k]["face_count"], plan["setups"][k]["face_count"]);
    EXPECT_EQ(data["setups"][k]["rotation_to_z"], plan["setups"][k]["rotation_to_z"]);
    EXPECT_EQ(data["setups"][k]["max_scallop_height"], plan["setups"][k]["max_scallop_height"]);
  }
  EXPECT_EQ(data["summary"]["coverage"], plan["coverage"]);
  EXPECT_EQ(data["summary"]["served_quality"], plan["served_quality"]);
  EXPECT_EQ(Decode<float>(data["face_scallop_f32"]).size(), plan["face_scallop_height"].size());
}

#else  // SP_HAVE_THREE_JS

TEST(PlanPage, WithoutThreeJsIsFailedPreconditionSayingHowToGetIt) {
  EXPECT_FALSE(PlanPageAvailable());
  const auto page = PlanPageHtml(Icosphere(1, 1), SetupPlan{});
  EXPECT_EQ(page.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(page.status().message()), HasSubstr("-DSP_HTML=ON"));
}

#endif  // SP_HAVE_THREE_JS

}  // namespace
}  // namespace sp
