// Config bad input: unknown keys and sections, wrong types, out-of-range values and
// syntax errors are refused with the file, line and key.
#include <gtest/gtest.h>

#include "core/config.h"
#include "core/demo_options.h"

namespace cylhon {
namespace {

using testing::Binding;
using testing::DemoOptions;
using testing::DemoSchema;
using testing::ValidationError;

TEST(Config, UnknownKeyNamesFileLineKeyAndSuggestion) {
  const std::string error = ValidationError("[demo]\n\nradiuss = 0.5\n");
  EXPECT_NE(error.find("demo.ini:3"), std::string::npos) << error;
  EXPECT_NE(error.find("'radiuss'"), std::string::npos) << error;
  EXPECT_NE(error.find("did you mean 'radius_m'"), std::string::npos) << error;
}

TEST(Config, AKeySetTwiceIsRefusedNamingTheSecondLine) {
  const std::string error = ValidationError("[demo]\nradius_m = 0.4\nname = a\nradius_m = 0.5\n");
  EXPECT_NE(error.find("demo.ini:4: [demo] radius_m is set twice"), std::string::npos) << error;
  EXPECT_EQ(ValidationError("[demo]\naxes = a\naxes = b\n"), "");  // a repeatable key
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
  EXPECT_NE(ValidationError("[demo]\nshape = sphere\n").find("one of: cube octahedron"),
            std::string::npos);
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
    // Parsed (a repeatable key may repeat), then refused by the key's binding on validation.
    Config::FromText("[demo]\nradius_m = 1\nradius_m = 2\n", "x.ini").Validate(DemoSchema());
    FAIL();
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("x.ini:3"), std::string::npos);
  }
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
