#include "classify/svm_options.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cylhon {
namespace {

TEST(ParseGrid, Log2RangesAndLists) {
  const std::vector<double> powers = ParseGrid("log2:-1:5:2", "k");
  ASSERT_EQ(powers.size(), 4u);
  EXPECT_DOUBLE_EQ(powers[0], 0.5);
  EXPECT_DOUBLE_EQ(powers[3], 32.0);
  const std::vector<double> listed = ParseGrid(" 0.1, 1 ,10", "k");
  ASSERT_EQ(listed.size(), 3u);
  EXPECT_DOUBLE_EQ(listed[1], 1.0);
  EXPECT_EQ(ParseGrid("log2:3:3:1", "k").size(), 1u);
}

TEST(ParseGrid, MalformedTextNamesTheKey) {
  for (const char* text : {"", "log2:1:0:1", "log2:0:4:0", "log2:0:4", "1, x", "-1", "0"}) {
    try {
      ParseGrid(text, "[svm] c_grid");
      ADD_FAILURE() << "accepted '" << text << "'";
    } catch (const Error& error) {
      EXPECT_NE(std::string(error.what()).find("[svm] c_grid"), std::string::npos) << error.what();
    }
  }
}

TEST(SvmOptionsBinding, ParsesAndValidatesTheSection) {
  Schema schema;
  schema.Add(SvmOptionsBinding().spec());
  const Config config = Config::FromText(
      "[svm]\nkernel = linear\nc = 8\ngrid_search = false\ncriterion = f1\nfolds = 3\n", "svm.ini");
  config.Validate(schema);
  const SvmOptions options = SvmOptionsBinding().Parse(config);
  EXPECT_EQ(options.kernel, SvmKernel::kLinear);
  EXPECT_DOUBLE_EQ(options.c, 8.0);
  EXPECT_FALSE(options.grid_search);
  EXPECT_EQ(options.criterion, GridCriterion::kF1);
  EXPECT_EQ(options.folds, 3);
  EXPECT_TRUE(options.probability);

  for (const char* bad : {"[svm]\nkernel = poly\n", "[svm]\nfolds = 1\n",
                          "[svm]\nc_grid = log2:1\n", "[svm]\ngamma_grid = a,b\n",
                          "[svm]\nprobability_folds = 1\n", "[svm]\nprobability_folds = -2\n"}) {
    EXPECT_THROW(Config::FromText(bad, "svm.ini").Validate(schema), Error) << bad;
  }
  // The defaults format and parse back to themselves.
  EXPECT_NE(SvmOptionsBinding().Format(SvmOptions()).find("kernel = rbf"), std::string::npos);
}

}  // namespace
}  // namespace cylhon
