#include "core/config.h"

#include <gtest/gtest.h>

#include "core/demo_options.h"

namespace cylhon {
namespace {

using testing::Binding;
using testing::DemoOptions;
using testing::DemoSchema;
using testing::Shape;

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

TEST(Config, ARepeatableKeyKeepsEveryLineAndSetReplacesThem) {
  Config config = Config::FromText("[demo]\naxes = a: 1, 2\nradius_m = 0.4\naxes = b: 3\n", "demo.ini");
  config.Validate(DemoSchema());
  EXPECT_EQ(Binding().Parse(config).axes, (std::vector<std::string>{"a: 1, 2", "b: 3"}));
  // As text it is one line per value, and reads back the same.
  const std::string text = config.ToText();
  EXPECT_NE(text.find("axes = a: 1, 2\naxes = b: 3\n"), std::string::npos) << text;
  const Config again = Config::FromText(text, "again.ini");
  again.Validate(DemoSchema());
  EXPECT_EQ(Binding().Parse(again).axes, Binding().Parse(config).axes);
  // A file layered on top, or --set, replaces the values (it does not add to them).
  Config layered = config;
  layered.Merge(Config::FromText("[demo]\naxes = c: 4\n", "top.ini"));
  layered.Validate(DemoSchema());
  EXPECT_EQ(Binding().Parse(layered).axes, std::vector<std::string>{"c: 4"});
  config.Set("demo.axes=d: 5");
  config.Validate(DemoSchema());
  EXPECT_EQ(Binding().Parse(config).axes, std::vector<std::string>{"d: 5"});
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

}  // namespace
}  // namespace cylhon
