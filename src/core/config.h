// Config files: INI sections map onto options structs field for field (STYLE §2).
//
//   const auto& binding = DescriptorOptionsBinding();           // declared by the stage
//   Config config = Config::Load("configs/default.ini");        // parse (syntax errors throw)
//   config.Set("descriptor.radius_m=0.4");                      // --set overrides win
//   config.Validate(schema);                                    // every section and key, before any work
//   DescriptorOptions options = binding.Parse(config);
//
// Errors are one line: "<file>:<line>: [section] key: what is wrong (accepted: ...)".
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"

namespace cylhon {

/// \brief One `key = value` as read, with where it came from (for error messages).
struct ConfigValue {
  std::string text;
  std::string source;  // file name, or "--set"
  int line = 0;        // 1-based; 0 when not from a file
  std::string Where() const;
};

/// \brief A parsed INI document plus --set overrides. Holds text only; bindings give it types.
class Config {
 public:
  /// \brief Parses an INI file; throws cylhon::Error naming the file and line on a syntax error.
  static Config Load(const std::string& path);
  static Config FromText(const std::string& text, const std::string& source_name);

  /// \brief Applies "section.key=value" (the CLI's --set); it wins over the file.
  void Set(const std::string& assignment);
  /// \brief Layers `other` on top of this (other's values win).
  void Merge(const Config& other);

  const ConfigValue* Find(const std::string& section, const std::string& key) const;
  /// \brief Where a key given twice in one file was given the second time, or nullptr. Its values
  /// are then joined by '\n'; only a repeatable key (KeySpec::repeatable) accepts that.
  const std::string* SecondSetting(const std::string& section, const std::string& key) const;
  const std::map<std::string, std::map<std::string, ConfigValue>>& sections() const {
    return sections_;
  }
  /// \brief Where each section header was seen (for "unknown section" errors).
  const std::map<std::string, ConfigValue>& section_sources() const { return section_sources_; }
  /// \brief The text of every value, "[section]\nkey = value\n" in sorted order (for provenance),
  /// leaving out the (section, key) pairs in `omit`. Parses back to the same values.
  std::string ToText(const std::vector<std::pair<std::string, std::string>>& omit = {}) const;
  /// \brief Names of the files this config was read from, in order.
  const std::vector<std::string>& files() const { return files_; }

  /// \brief Checks every section and key against the schema: unknown section or key (with the closest
  /// known name), wrong type, out of range. Throws cylhon::Error on the first problem.
  void Validate(const class Schema& schema) const;

 private:
  void Put(const std::string& section, const std::string& key, ConfigValue value);
  std::map<std::string, std::map<std::string, ConfigValue>> sections_;
  std::map<std::string, ConfigValue> section_sources_;
  std::map<std::pair<std::string, std::string>, std::string> second_settings_;
  std::vector<std::string> files_;
};

/// \brief One key of one section, type-erased: how to parse it into an options struct and document it.
struct KeySpec {
  std::string key;
  std::string doc;       // one line, written above the key in default.ini
  std::string accepted;  // "a number in [0.1, 10]", "one of: cube, octahedron", ...
  // Parses text into the field of the options struct at `options`; returns an error text or nullopt.
  std::function<std::optional<std::string>(const std::string& text, void* options)> parse;
  // Formats the field of the options struct at `options`.
  std::function<std::string(const void* options)> format;
  // May be given several times in one file (one value per line, '\n'-joined); --set replaces all.
  bool repeatable = false;
};

/// \brief The keys of one INI section, bound to one options struct.
struct SectionSpec {
  std::string name;
  std::string doc;
  std::vector<KeySpec> keys;
  std::function<std::shared_ptr<void>()> make_default;  // a default-constructed options struct
  // Cross-field validation after all keys are parsed; returns an error text or nullopt.
  std::function<std::optional<std::string>(const void* options)> check;
  const KeySpec* Find(const std::string& key) const;
};

/// \brief All sections a run may see. Built once by the CLI from every stage's binding.
class Schema {
 public:
  void Add(const SectionSpec& section);
  const SectionSpec* Find(const std::string& name) const;
  const std::vector<SectionSpec>& sections() const { return sections_; }
  /// \brief default.ini: every section and key with its default and a comment.
  std::string DefaultIni() const;

 private:
  std::vector<SectionSpec> sections_;
};

/// \brief The closest name by edit distance (for "did you mean"), or "" when nothing is close.
std::string ClosestName(const std::string& name, const std::vector<std::string>& candidates);

/// \brief Binds the keys of one section onto the fields of `Options`.
template <typename Options>
class OptionsBinding {
 public:
  OptionsBinding(std::string section, std::string doc);

  OptionsBinding& Real(const char* key, double Options::*field, double min, double max,
                       const char* doc);
  OptionsBinding& Int(const char* key, int Options::*field, int min, int max, const char* doc);
  OptionsBinding& Flag(const char* key, bool Options::*field, const char* doc);
  OptionsBinding& Text(const char* key, std::string Options::*field, const char* doc);
  /// \brief A repeatable key: each `key = value` line of a file adds one value; --set replaces them.
  OptionsBinding& Lines(const char* key, std::vector<std::string> Options::*field, const char* doc);
  template <typename Enum>
  OptionsBinding& Choice(const char* key, Enum Options::*field,
                         std::vector<std::pair<std::string, Enum>> names, const char* doc);
  /// \brief Cross-field check: returns an error text (naming the keys) or "" when fine.
  OptionsBinding& Check(std::function<std::string(const Options&)> check);

  /// \brief The options of this section: defaults overridden by the config's values.
  Options Parse(const Config& config) const;
  /// \brief "key = value" lines of every key (for HDF5 attributes and provenance).
  std::string Format(const Options& options) const;
  /// \brief The formatted value of one key.
  std::string FormatKey(const Options& options, const std::string& key) const;
  const SectionSpec& spec() const { return spec_; }

 private:
  SectionSpec spec_;
};

namespace config_detail {
std::optional<std::string> ParseReal(const std::string& text, double min, double max, double* out);
std::optional<std::string> ParseInt(const std::string& text, int min, int max, int* out);
std::optional<std::string> ParseFlag(const std::string& text, bool* out);
std::string FormatReal(double value);
std::string RangeText(double min, double max, bool integer);
/// \brief A repeatable key's text as its values (trimmed, empty lines dropped), and back.
std::vector<std::string> SplitLines(const std::string& text);
std::string JoinLines(const std::vector<std::string>& lines);
void ApplySection(const SectionSpec& spec, const Config& config, void* options);
}  // namespace config_detail

// ---- template bodies ----

template <typename Options>
OptionsBinding<Options>::OptionsBinding(std::string section, std::string doc) {
  spec_.name = std::move(section);
  spec_.doc = std::move(doc);
  spec_.make_default = [] { return std::static_pointer_cast<void>(std::make_shared<Options>()); };
}

template <typename Options>
OptionsBinding<Options>& OptionsBinding<Options>::Real(const char* key, double Options::*field,
                                                       double min, double max, const char* doc) {
  spec_.keys.push_back(
      {key, doc, config_detail::RangeText(min, max, false),
       [field, min, max](const std::string& text, void* options) {
         return config_detail::ParseReal(text, min, max, &(static_cast<Options*>(options)->*field));
       },
       [field](const void* options) {
         return config_detail::FormatReal(static_cast<const Options*>(options)->*field);
       }});
  return *this;
}

template <typename Options>
OptionsBinding<Options>& OptionsBinding<Options>::Int(const char* key, int Options::*field, int min,
                                                      int max, const char* doc) {
  spec_.keys.push_back(
      {key, doc, config_detail::RangeText(min, max, true),
       [field, min, max](const std::string& text, void* options) {
         return config_detail::ParseInt(text, min, max, &(static_cast<Options*>(options)->*field));
       },
       [field](const void* options) {
         return std::to_string(static_cast<const Options*>(options)->*field);
       }});
  return *this;
}

template <typename Options>
OptionsBinding<Options>& OptionsBinding<Options>::Flag(const char* key, bool Options::*field,
                                                       const char* doc) {
  spec_.keys.push_back({key, doc, "true or false",
                        [field](const std::string& text, void* options) {
                          return config_detail::ParseFlag(
                              text, &(static_cast<Options*>(options)->*field));
                        },
                        [field](const void* options) {
                          return std::string(static_cast<const Options*>(options)->*field ? "true"
                                                                                         : "false");
                        }});
  return *this;
}

template <typename Options>
OptionsBinding<Options>& OptionsBinding<Options>::Text(const char* key, std::string Options::*field,
                                                       const char* doc) {
  spec_.keys.push_back({key, doc, "any text",
                        [field](const std::string& text, void* options) {
                          static_cast<Options*>(options)->*field = text;
                          return std::optional<std::string>();
                        },
                        [field](const void* options) {
                          return static_cast<const Options*>(options)->*field;
                        }});
  return *this;
}

template <typename Options>
OptionsBinding<Options>& OptionsBinding<Options>::Lines(const char* key,
                                                        std::vector<std::string> Options::*field,
                                                        const char* doc) {
  spec_.keys.push_back({key, doc, "repeatable: one value per line",
                        [field](const std::string& text, void* options) {
                          static_cast<Options*>(options)->*field = config_detail::SplitLines(text);
                          return std::optional<std::string>();
                        },
                        [field](const void* options) {
                          return config_detail::JoinLines(static_cast<const Options*>(options)->*field);
                        },
                        true});
  return *this;
}

template <typename Options>
template <typename Enum>
OptionsBinding<Options>& OptionsBinding<Options>::Choice(
    const char* key, Enum Options::*field, std::vector<std::pair<std::string, Enum>> names,
    const char* doc) {
  std::string accepted = "one of:";
  for (const auto& [name, value] : names) accepted += " " + name;
  spec_.keys.push_back(
      {key, doc, accepted,
       [field, names, accepted](const std::string& text, void* options) {
         for (const auto& [name, value] : names) {
           if (name == text) {
             static_cast<Options*>(options)->*field = value;
             return std::optional<std::string>();
           }
         }
         return std::optional<std::string>("'" + text + "' is not " + accepted);
       },
       [field, names](const void* options) {
         for (const auto& [name, value] : names) {
           if (value == static_cast<const Options*>(options)->*field) return name;
         }
         return std::string("?");
       }});
  return *this;
}

template <typename Options>
OptionsBinding<Options>& OptionsBinding<Options>::Check(
    std::function<std::string(const Options&)> check) {
  spec_.check = [check](const void* options) -> std::optional<std::string> {
    std::string problem = check(*static_cast<const Options*>(options));
    if (problem.empty()) return std::nullopt;
    return problem;
  };
  return *this;
}

template <typename Options>
Options OptionsBinding<Options>::Parse(const Config& config) const {
  Options options;
  config_detail::ApplySection(spec_, config, &options);
  return options;
}

template <typename Options>
std::string OptionsBinding<Options>::Format(const Options& options) const {
  std::string text;
  for (const KeySpec& key : spec_.keys) text += key.key + " = " + key.format(&options) + "\n";
  return text;
}

template <typename Options>
std::string OptionsBinding<Options>::FormatKey(const Options& options,
                                               const std::string& key) const {
  const KeySpec* spec = spec_.Find(key);
  CYLHON_CHECK(spec != nullptr);
  return spec->format(&options);
}

}  // namespace cylhon
