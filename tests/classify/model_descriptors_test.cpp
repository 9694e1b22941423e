#include "classify/model_descriptors.h"

#include <gtest/gtest.h>

#include <string>

#include "core/error.h"

namespace cylhon {
namespace {

DescriptorSet Described(const std::string& options_text, int dimension) {
  DescriptorSet set;
  set.dimension = dimension;
  set.attributes["descriptor_options"] = options_text;
  set.attributes["descriptor.hypotheses"] = "4";  // a row-set option: not part of the layout
  return set;
}

std::string LayoutError(const DescriptorSet& scored, const DescriptorSet& trained) {
  try {
    CheckSameLayout(DescriptorLayout(scored), DescriptorLayout(trained), "scored.h5",
                    "m.svm.descriptors");
  } catch (const Error& error) {
    return error.what();
  }
  return "";
}

TEST(ModelDescriptors, LayoutHoldsKindDimensionAndLayoutOptionsOnly) {
  const auto layout = DescriptorLayout(Described("radius_m = 0.5\nradial_cuts = 5\n", 1280));
  EXPECT_EQ(layout.at("dimension"), "1280");
  EXPECT_EQ(layout.at("descriptor"), "cylinder");
  EXPECT_EQ(layout.at("descriptor.radius_m"), "0.5");
  EXPECT_EQ(layout.at("descriptor.radial_cuts"), "5");
  EXPECT_EQ(layout.count("descriptor.hypotheses"), 0u);
  // The row-set keys of the descriptor_options text (as cylhon describe writes it) are left out.
  const auto described = DescriptorLayout(Described(
      "radius_m = 0.5\nhypotheses = 8\ntrue_front_rows = true\nviews = single\nmin_points = 5\n",
      1280));
  EXPECT_EQ(described.count("descriptor.radius_m"), 1u);
  for (const std::string key : {"hypotheses", "true_front_rows", "views", "min_points"}) {
    EXPECT_EQ(described.count("descriptor." + key), 0u) << key;
  }
  DescriptorSet global;
  global.dimension = 308;
  global.attributes["descriptor"] = "vfh";
  EXPECT_EQ(DescriptorLayout(global).at("descriptor"), "vfh");
}

TEST(ModelDescriptors, FormattedLayoutParsesBack) {
  const auto layout =
      DescriptorLayout(Described("radius_m = 0.5\npolyhedron = icosahedron\n", 2000));
  const std::string text = FormatModelLayout(layout, "train.h5", "cylhon train test");
  EXPECT_NE(text.find("train.h5"), std::string::npos);
  EXPECT_EQ(ParseModelLayout(text, "m.svm.descriptors"), layout);
}

TEST(ModelDescriptors, ParseRefusesMalformedText) {
  EXPECT_THROW(ParseModelLayout("# only a comment\n", "m.svm.descriptors"), Error);
  try {
    ParseModelLayout("dimension = 8\nnot an assignment\n", "m.svm.descriptors");
    FAIL();
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("m.svm.descriptors:2"), std::string::npos)
        << error.what();
  }
}

TEST(ModelDescriptors, SameLayoutPassesAndADifferentOneNamesTheKey) {
  const DescriptorSet trained = Described("radius_m = 0.5\nradial_cuts = 5\n", 1280);
  EXPECT_EQ(LayoutError(trained, trained), "");
  // Row-set options may differ.
  DescriptorSet more_hypotheses = trained;
  more_hypotheses.attributes["descriptor.hypotheses"] = "8";
  EXPECT_EQ(LayoutError(more_hypotheses, trained), "");
  // A single-view model scores descriptors made with views = cpc, even from an older layout file
  // that lists the row-set keys.
  auto older_file = DescriptorLayout(trained);
  older_file["descriptor.views"] = "single";
  older_file["descriptor.hypotheses"] = "4";
  EXPECT_NO_THROW(CheckSameLayout(
      DescriptorLayout(Described("radius_m = 0.5\nradial_cuts = 5\nviews = cpc\n", 1280)),
      older_file, "scored.h5", "m.svm.descriptors"));
  const std::string error =
      LayoutError(Described("radius_m = 0.5\nradial_cuts = 4\n", 1024), trained);
  EXPECT_NE(error.find("scored.h5: descriptor.radial_cuts is 4 but the model was trained on 5"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("m.svm.descriptors"), std::string::npos) << error;
  // A key only one side has is a difference too.
  EXPECT_NE(LayoutError(Described("radius_m = 0.5\n", 1280), trained).find("(not set)"),
            std::string::npos);
  EXPECT_NE(LayoutError(Described("radius_m = 0.5\nradial_cuts = 5\n", 640), trained)
                .find("dimension is 640"),
            std::string::npos);
}

}  // namespace
}  // namespace cylhon
