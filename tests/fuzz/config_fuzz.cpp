// libFuzzer target: Config::FromText, Validate against a small schema, Parse into an options
// struct, ToText round trip (core/config.h). Any input must parse or throw cylhon::Error.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/config.h"
#include "core/error.h"

namespace {

enum class Shape { kCube, kOctahedron };
struct FuzzOptions {
  double radius_m = 0.5;   // a real in a range
  int bins = 8;            // an int in a range
  bool enabled = true;     // a flag
  std::string name = "x";  // free text
  Shape shape = Shape::kCube;
};

const cylhon::OptionsBinding<FuzzOptions>& Binding() {
  static const cylhon::OptionsBinding<FuzzOptions> binding = [] {
    cylhon::OptionsBinding<FuzzOptions> b("fuzz", "fuzz section");
    b.Real("radius_m", &FuzzOptions::radius_m, 0.01, 10, "radius")
        .Int("bins", &FuzzOptions::bins, 1, 64, "bins")
        .Flag("enabled", &FuzzOptions::enabled, "flag")
        .Text("name", &FuzzOptions::name, "text")
        .Choice("shape", &FuzzOptions::shape,
                {{"cube", Shape::kCube}, {"octahedron", Shape::kOctahedron}}, "shape")
        .Check([](const FuzzOptions& o) {
          return o.bins > 32 && o.radius_m > 5 ? std::string("bins and radius_m too large") : "";
        });
    return b;
  }();
  return binding;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  cylhon::Schema schema;
  schema.Add(Binding().spec());
  try {
    cylhon::Config config = cylhon::Config::FromText(text, "fuzz.ini");
    // ToText of a parsed file reads back to the same text (provenance is faithful), except for a
    // value starting with '#' or ';' (written as "key = #..." it reads back as a comment: fuzz
    // finding, see tests/io/fuzz_regressions_bad_input_test.cpp).
    bool comment_like = false;
    for (const auto& [section, keys] : config.sections()) {
      for (const auto& [key, value] : keys) {
        comment_like |= !value.text.empty() && (value.text[0] == '#' || value.text[0] == ';');
      }
    }
    const std::string canonical = config.ToText();
    cylhon::Config again = cylhon::Config::FromText(canonical, "canonical.ini");
    if (!comment_like && again.ToText() != canonical) __builtin_trap();
    // The first line doubles as a --set override.
    const std::string first = text.substr(0, text.find('\n'));
    try {
      config.Set(first);
    } catch (const cylhon::Error&) {
    }
    config.Validate(schema);
    const FuzzOptions options = Binding().Parse(config);
    (void)Binding().Format(options);
  } catch (const cylhon::Error&) {
  }
  return 0;
}
