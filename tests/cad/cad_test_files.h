// STEP test inputs: the files of tests/data/step and variants written from them at test time.
#ifndef SETUP_PLANNER_TESTS_CAD_CAD_TEST_FILES_H_
#define SETUP_PLANNER_TESTS_CAD_CAD_TEST_FILES_H_

#include <regex>
#include <string>

#include "core/cad/load_part.h"
#include "core/cad/step_reader.h"
#include "core/mesh/mesh_reader.h"
#include "gtest/gtest.h"

namespace sp::testing {

// Default options that read STEP in this process (the test links core_cad_step), so a failure of
// the reader shows in the test's own stack and under its sanitizers.
inline PartLoadOptions InProcessStep() {
  PartLoadOptions options;
  options.step_in_process = &ReadStep;
  return options;
}

inline std::string StepPath(const std::string& name) { return std::string(SP_SOURCE_DIR) + "/tests/data/step/" + name; }

inline std::string ReadStepText(const std::string& name) {
  auto bytes = ReadFileBytes(StepPath(name));
  EXPECT_TRUE(bytes.ok()) << bytes.status();
  return bytes.ok() ? *bytes : std::string();
}

// The CAx-IF files declare millimetres as entity #12.
inline const char kMillimetreUnit[] = "#12=(LENGTH_UNIT()NAMED_UNIT(*)SI_UNIT(.MILLI.,.METRE.)) ;";

inline std::string ReplaceOnce(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The same numbers, declared as inches (a conversion-based unit of 25.4 mm).
inline std::string WithInchUnit(const std::string& mm_text) {
  return ReplaceOnce(mm_text, kMillimetreUnit,
                     "#12=(CONVERSION_BASED_UNIT('INCH',#9001)LENGTH_UNIT()NAMED_UNIT(#9002)) ;\n"
                     "#9001=LENGTH_MEASURE_WITH_UNIT(LENGTH_MEASURE(25.4),#9003) ;\n"
                     "#9003=(LENGTH_UNIT()NAMED_UNIT(*)SI_UNIT(.MILLI.,.METRE.)) ;\n"
                     "#9002=DIMENSIONAL_EXPONENTS(1.,0.,0.,0.,0.,0.,0.) ;");
}

inline std::string WithMetreUnit(const std::string& mm_text) {
  return ReplaceOnce(mm_text, kMillimetreUnit, "#12=(LENGTH_UNIT()NAMED_UNIT(*)SI_UNIT($,.METRE.)) ;");
}

// The solid's closed shell as an open shell of a surface model: the same faces, no solid.
inline std::string AsSurfaceModel(const std::string& text) {
  std::string s = std::regex_replace(text, std::regex("MANIFOLD_SOLID_BREP\\('([^']*)',(#\\d+)\\)"),
                                     "SHELL_BASED_SURFACE_MODEL('$1',($2))");
  s = std::regex_replace(s, std::regex("CLOSED_SHELL"), "OPEN_SHELL");
  return std::regex_replace(s, std::regex("ADVANCED_BREP_SHAPE_REPRESENTATION"),
                            "MANIFOLD_SURFACE_SHAPE_REPRESENTATION");
}

// An AP242 file whose only geometry is a tessellated solid (a tetrahedron of TRIANGULATED_FACE):
// OpenCASCADE 7.6 has no B-rep to transfer.
inline std::string TessellatedOnlyStep() {
  return "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION((''),'2;1');\n"
         "FILE_NAME('t','2020-01-01T00:00:00',(''),(''),'','','');\n"
         "FILE_SCHEMA(('AP242_MANAGED_MODEL_BASED_3D_ENGINEERING_MIM_LF { 1 0 10303 442 1 1 4 }'));\nENDSEC;\n"
         "DATA;\n"
         "#1=APPLICATION_CONTEXT('managed model based 3d engineering');\n"
         "#2=PRODUCT_CONTEXT('',#1,'mechanical');\n"
         "#3=PRODUCT('t','t','',(#2));\n"
         "#4=PRODUCT_DEFINITION_FORMATION('','',#3);\n"
         "#5=PRODUCT_DEFINITION_CONTEXT('part definition',#1,'design');\n"
         "#6=PRODUCT_DEFINITION('design','',#4,#5);\n"
         "#7=PRODUCT_DEFINITION_SHAPE('','',#6);\n"
         "#8=SHAPE_DEFINITION_REPRESENTATION(#7,#9);\n"
         "#9=TESSELLATED_SHAPE_REPRESENTATION('',(#10),#20);\n"
         "#10=TESSELLATED_SOLID('',(#11),$);\n"
         "#11=TRIANGULATED_FACE('',#12,4,((0.,0.,1.)),$,(1,2,3,4),((1,3,2),(1,2,4),(2,3,4),(1,4,3)));\n"
         "#12=COORDINATES_LIST('',4,((0.,0.,0.),(1.,0.,0.),(0.,1.,0.),(0.,0.,1.)));\n"
         "#20=(GEOMETRIC_REPRESENTATION_CONTEXT(3)GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT((#21))"
         "GLOBAL_UNIT_ASSIGNED_CONTEXT((#22,#23,#24))REPRESENTATION_CONTEXT('',''));\n"
         "#21=UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE(1.E-05),#22,'','');\n"
         "#22=(LENGTH_UNIT()NAMED_UNIT(*)SI_UNIT(.MILLI.,.METRE.));\n"
         "#23=(NAMED_UNIT(*)PLANE_ANGLE_UNIT()SI_UNIT($,.RADIAN.));\n"
         "#24=(NAMED_UNIT(*)SI_UNIT($,.STERADIAN.)SOLID_ANGLE_UNIT());\n"
         "ENDSEC;\nEND-ISO-10303-21;\n";
}

}  // namespace sp::testing

#endif  // SETUP_PLANNER_TESTS_CAD_CAD_TEST_FILES_H_
