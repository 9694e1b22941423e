#include "core/config.h"

#include <gtest/gtest.h>

namespace cylhon {
namespace {

enum class Shape { kCube, kOctahedron };

struct DemoOptions {
  double radius_m = 0.5;
  int azimuth_cuts = 8;
  bool equal_area = false;
  std::string name = "x";
  Shape shape = Shape::kOctahedron;
};

const OptionsBinding<DemoOptions>& Binding() {
  static const auto* binding = [] {
    auto* b = new OptionsBinding<DemoOptions>("demo", "a demo section");
    b->Real("radius_m", &DemoOptions::radius_m, 0.05, 5.0, "cylinder radius")
        .Int("azimuth_cuts", &DemoOptions::azimuth_cuts, 1, 64, "sectors")
        .Flag("equal_area", &DemoOptions::equal_area, "equal-area rings")
        .Text("name", &DemoOptions::name, "a name")
        .Choice("shape", &DemoOptions::shape, {{"cube", Shape::kCube}, {"octahedron", Shape::kOctahedron}},
                "polyhedron");
    return b;
  }();
  return *binding;
}

Schema DemoSchema() {
  Schema schema;
  schema.Add(Binding().spec());
  return schema;
}

std::string ValidationError(const std::string& text) {
  try {
    Config::FromText(text, "demo.ini").Validate(DemoSchema());
  } catch (const Error& error) {
    return error.what();
  }
  return "";
}

TEST(Config, ParsesEveryTypeAndKeepsDefaults) {
  const Config config = Config::FromText(
      "# comment\n[demo]\nradius_m = 0.4  # inline\nequal_area = true\nshape = cube\n", "demo.ini");
  config.Validate(DemoSchema());
  const DemoOptions options = Binding().Parse(config);
  EXPECT_DOUBLE_EQ(options.radius_m, 0.4);
  EXPECT_EQ(options.azimuth_cuts, 8);
  EXPECT_TRUE(options.equal_area);
  EXPECT_EQ(options.shape, Shape::kCube);
}

TEST(Config, SetOverridesTheFile) {
  Config config = Config::FromText("[demo]\nradius_m = 0.4\n", "demo.ini");
  config.Set("demo.radius_m=0.7");
  EXPECT_DOUBLE_EQ(Binding().Parse(config).radius_m, 0.7);
}

TEST(Config, UnknownKeyNamesFileLineKeyAndSuggestion) {
  const std::string error = ValidationError("[demo]\n\nradiuss = 0.5\n");
  EXPECT_NE(error.find("demo.ini:3"), std::string::npos) << error;
  EXPECT_NE(error.find("'radiuss'"), std::string::npos) << error;
  EXPECT_NE(error.find("did you mean 'radius_m'"), std::string::npos) << error;
}

TEST(Config, UnknownSectionIsRefused) {
  const std::string error = ValidationError("[dmeo]\nradius_m = 0.5\n");
  EXPECT_NE(error.find("unknown section [dmeo]"), std::string::npos) << error;
  EXPECT_NE(error.find("did you mean 'demo'"), std::string::npos) << error;
}

TEST(Config, WrongTypeIsRefusedWithWhatIsAccepted) {
  const std::string error = ValidationError("[demo]\nazimuth_cuts = eight\n");
  EXPECT_NE(error.find("azimuth_cuts"), std::string::npos) << error;
  EXPECT_NE(error.find("not a whole number"), std::string::npos) << error;
  EXPECT_NE(error.find("[1, 64]"), std::string::npos) << error;
  EXPECT_NE(ValidationError("[demo]\nazimuth_cuts = 8.5\n"), "");
  EXPECT_NE(ValidationError("[demo]\nequal_area = maybe\n"), "");
  EXPECT_NE(ValidationError("[demo]\nshape = sphere\n").find("one of: cube octahedron"), std::string::npos);
}

TEST(Config, OutOfRangeIsRefused) {
  EXPECT_NE(ValidationError("[demo]\nradius_m = 9\n").find("out of range"), std::string::npos);
  EXPECT_NE(ValidationError("[demo]\nradius_m = nan\n"), "");
  EXPECT_EQ(ValidationError("[demo]\nradius_m = 5\n"), "");
}

TEST(Config, SyntaxErrorsNameTheLine) {
  EXPECT_THROW(Config::FromText("[demo\n", "x.ini"), Error);
  EXPECT_THROW(Config::FromText("radius_m = 1\n", "x.ini"), Error);
  EXPECT_THROW(Config::FromText("[demo]\nradius_m\n", "x.ini"), Error);
  try {
    Config::FromText("[demo]\nradius_m = 1\nradius_m = 2\n", "x.ini");
    FAIL();
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("x.ini:3"), std::string::npos);
  }
}

TEST(Config, DefaultIniListsEveryKeyAndParsesBack) {
  const std::string text = DemoSchema().DefaultIni();
  for (const char* key : {"radius_m", "azimuth_cuts", "equal_area", "name", "shape"}) {
    EXPECT_NE(text.find(std::string(key) + " = "), std::string::npos) << key;
  }
  const Config config = Config::FromText(text, "default.ini");
  config.Validate(DemoSchema());
  EXPECT_EQ(Binding().Format(Binding().Parse(config)), Binding().Format(DemoOptions()));
}

TEST(Config, CrossFieldCheckIsApplied) {
  OptionsBinding<DemoOptions> binding("demo", "d");
  binding.Real("radius_m", &DemoOptions::radius_m, 0, 10, "r").Check([](const DemoOptions& o) {
    return o.radius_m > 2 ? std::string("radius_m must not exceed 2") : std::string();
  });
  EXPECT_THROW(binding.Parse(Config::FromText("[demo]\nradius_m = 3\n", "x.ini")), Error);
  EXPECT_NO_THROW(binding.Parse(Config::FromText("[demo]\nradius_m = 1\n", "x.ini")));
}

}  // namespace
}  // namespace cylhon
