#include "core/config.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace cylhon {
namespace {

std::string Trim(const std::string& text) {
  const auto begin = text.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  const auto end = text.find_last_not_of(" \t\r");
  return text.substr(begin, end - begin + 1);
}

// A comment starts with '#' or ';' at the line start or after white space.
std::string StripComment(const std::string& line) {
  for (size_t i = 0; i < line.size(); ++i) {
    if ((line[i] == '#' || line[i] == ';') && (i == 0 || line[i - 1] == ' ' || line[i - 1] == '\t')) {
      return line.substr(0, i);
    }
  }
  return line;
}

bool IsName(const std::string& name) {
  if (name.empty()) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> previous(b.size() + 1), current(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) previous[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    current[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t substitution = previous[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, substitution});
    }
    std::swap(previous, current);
  }
  return previous[b.size()];
}

std::string Suggestion(const std::string& name, const std::vector<std::string>& known) {
  const std::string closest = ClosestName(name, known);
  std::string text;
  if (!closest.empty()) text += "; did you mean '" + closest + "'?";
  text += " (known:";
  for (const auto& k : known) text += " " + k;
  return text + ")";
}

}  // namespace

std::string ConfigValue::Where() const {
  if (line > 0) return source + ":" + std::to_string(line);
  return source;
}

Config Config::Load(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw Error(path + ": cannot open config file");
  std::stringstream buffer;
  buffer << file.rdbuf();
  Config config = FromText(buffer.str(), path);
  return config;
}

Config Config::FromText(const std::string& text, const std::string& source_name) {
  Config config;
  config.files_.push_back(source_name);
  std::istringstream lines(text);
  std::string raw_line;
  std::string section;
  int line_number = 0;
  while (std::getline(lines, raw_line)) {
    ++line_number;
    const std::string line = Trim(StripComment(raw_line));
    if (line.empty()) continue;
    const std::string where = source_name + ":" + std::to_string(line_number);
    if (line.front() == '[') {
      if (line.back() != ']') throw Error(where + ": section header must look like [name]");
      section = Trim(line.substr(1, line.size() - 2));
      if (!IsName(section)) throw Error(where + ": bad section name '" + section + "'");
      config.section_sources_.emplace(section, ConfigValue{"", source_name, line_number});
      config.sections_[section];
      continue;
    }
    const auto equals = line.find('=');
    if (equals == std::string::npos) throw Error(where + ": expected 'key = value', got '" + line + "'");
    const std::string key = Trim(line.substr(0, equals));
    if (section.empty()) throw Error(where + ": key '" + key + "' appears before any [section]");
    if (!IsName(key)) throw Error(where + ": bad key name '" + key + "'");
    const std::string text = Trim(line.substr(equals + 1));
    auto existing = config.sections_[section].find(key);
    if (existing != config.sections_[section].end()) {
      // Kept for a repeatable key; any other key is refused as set twice (ApplySection).
      config.second_settings_.emplace(std::make_pair(section, key), where);
      existing->second.text += "\n" + text;
      continue;
    }
    config.Put(section, key, ConfigValue{text, source_name, line_number});
  }
  return config;
}

void Config::Put(const std::string& section, const std::string& key, ConfigValue value) {
  section_sources_.emplace(section, ConfigValue{"", value.source, value.line});
  second_settings_.erase({section, key});  // the value replaces every earlier one
  sections_[section][key] = std::move(value);
}

void Config::Set(const std::string& assignment) {
  const auto equals = assignment.find('=');
  const auto dot = assignment.find('.');
  if (equals == std::string::npos || dot == std::string::npos || dot > equals) {
    throw UsageError("--set " + assignment + ": expected section.key=value");
  }
  const std::string section = Trim(assignment.substr(0, dot));
  const std::string key = Trim(assignment.substr(dot + 1, equals - dot - 1));
  if (!IsName(section) || !IsName(key)) {
    throw UsageError("--set " + assignment + ": expected section.key=value");
  }
  Put(section, key, ConfigValue{Trim(assignment.substr(equals + 1)), "--set", 0});
}

void Config::Merge(const Config& other) {
  for (const auto& [section, keys] : other.sections_) {
    const auto source = other.section_sources_.find(section);
    if (source != other.section_sources_.end()) section_sources_.emplace(section, source->second);
    sections_[section];
    for (const auto& [key, value] : keys) {
      sections_[section][key] = value;
      second_settings_.erase({section, key});
      const auto second = other.second_settings_.find({section, key});
      if (second != other.second_settings_.end()) second_settings_.insert(*second);
    }
  }
  files_.insert(files_.end(), other.files_.begin(), other.files_.end());
}

const ConfigValue* Config::Find(const std::string& section, const std::string& key) const {
  const auto keys = sections_.find(section);
  if (keys == sections_.end()) return nullptr;
  const auto value = keys->second.find(key);
  return value == keys->second.end() ? nullptr : &value->second;
}

const std::string* Config::SecondSetting(const std::string& section, const std::string& key) const {
  const auto it = second_settings_.find({section, key});
  return it == second_settings_.end() ? nullptr : &it->second;
}

std::string Config::ToText(const std::vector<std::pair<std::string, std::string>>& omit) const {
  std::string text;
  for (const auto& [section, keys] : sections_) {
    std::string lines;
    for (const auto& [key, value] : keys) {
      if (std::find(omit.begin(), omit.end(), std::make_pair(section, key)) != omit.end()) continue;
      // A value starting with '#' or ';' must not follow white space, or it reads back as a comment.
      for (size_t start = 0;;) {  // a repeated key: one line per value
        const size_t end = value.text.find('\n', start);
        const std::string part = value.text.substr(start, end - start);
        const bool comment_like = !part.empty() && (part[0] == '#' || part[0] == ';');
        lines += key + (comment_like ? " =" : " = ") + part + "\n";
        if (end == std::string::npos) break;
        start = end + 1;
      }
    }
    if (!lines.empty() || keys.empty()) text += "[" + section + "]\n" + lines;
  }
  return text;
}

void Config::Validate(const Schema& schema) const {
  std::vector<std::string> section_names;
  for (const auto& section : schema.sections()) section_names.push_back(section.name);
  for (const auto& [section, keys] : sections_) {
    const SectionSpec* spec = schema.Find(section);
    if (spec == nullptr) {
      const auto source = section_sources_.find(section);
      const std::string where = source != section_sources_.end() ? source->second.Where() : "config";
      throw Error(where + ": unknown section [" + section + "]" + Suggestion(section, section_names));
    }
    config_detail::ApplySection(*spec, *this, spec->make_default().get());
  }
}

const KeySpec* SectionSpec::Find(const std::string& key) const {
  for (const auto& spec : keys) {
    if (spec.key == key) return &spec;
  }
  return nullptr;
}

void Schema::Add(const SectionSpec& section) {
  CYLHON_CHECK(Find(section.name) == nullptr);
  sections_.push_back(section);
}

const SectionSpec* Schema::Find(const std::string& name) const {
  for (const auto& section : sections_) {
    if (section.name == name) return &section;
  }
  return nullptr;
}

std::string Schema::DefaultIni() const {
  std::string text =
      "# cylhon default configuration: every section and key with its default value.\n"
      "# Generated by `cylhon --print-default-config`; a test keeps this file in step with the code.\n";
  for (const auto& section : sections_) {
    text += "\n# " + section.doc + "\n[" + section.name + "]\n";
    const auto defaults = section.make_default();
    for (const auto& key : section.keys) {
      text += "# " + key.doc + " (" + key.accepted + ")\n";
      const std::string value = key.format(defaults.get());
      if (key.repeatable && value.empty()) {
        text += "# " + key.key + " = ...\n";
        continue;
      }
      for (const std::string& line : key.repeatable ? config_detail::SplitLines(value)
                                                    : std::vector<std::string>{value})
        text += key.key + " = " + line + "\n";
    }
  }
  return text;
}

std::string ClosestName(const std::string& name, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_distance = std::max<size_t>(3, name.size() / 3) + 1;
  for (const auto& candidate : candidates) {
    const size_t distance = EditDistance(name, candidate);
    if (distance < best_distance) {
      best_distance = distance;
      best = candidate;
    }
  }
  return best;
}

namespace config_detail {

std::optional<std::string> ParseReal(const std::string& text, double min, double max, double* out) {
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(value)) {
    return "'" + text + "' is not a number";
  }
  if (value < min || value > max) return FormatReal(value) + " is out of range";
  *out = value;
  return std::nullopt;
}

std::optional<std::string> ParseInt(const std::string& text, int min, int max, int* out) {
  errno = 0;
  char* end = nullptr;
  const long value = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) {
    return "'" + text + "' is not a whole number";
  }
  if (value < min || value > max) return std::to_string(value) + " is out of range";
  *out = static_cast<int>(value);
  return std::nullopt;
}

std::optional<std::string> ParseFlag(const std::string& text, bool* out) {
  if (text == "true" || text == "1" || text == "yes" || text == "on") {
    *out = true;
  } else if (text == "false" || text == "0" || text == "no" || text == "off") {
    *out = false;
  } else {
    return "'" + text + "' is not true or false";
  }
  return std::nullopt;
}

std::string FormatReal(double value) {
  std::ostringstream stream;
  stream.precision(12);
  stream << value;
  return stream.str();
}

std::string RangeText(double min, double max, bool integer) {
  return std::string(integer ? "a whole number" : "a number") + " in [" + FormatReal(min) + ", " +
         FormatReal(max) + "]";
}

std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream stream(text);
  std::string line;
  while (std::getline(stream, line)) {
    line = Trim(line);
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

std::string JoinLines(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += (text.empty() ? "" : "\n") + line;
  return text;
}

void ApplySection(const SectionSpec& spec, const Config& config, void* options) {
  const auto keys = config.sections().find(spec.name);
  if (keys != config.sections().end()) {
    std::vector<std::string> known;
    for (const auto& key : spec.keys) known.push_back(key.key);
    for (const auto& [key, value] : keys->second) {
      const KeySpec* key_spec = spec.Find(key);
      if (key_spec == nullptr) {
        throw Error(value.Where() + ": unknown key '" + key + "' in [" + spec.name + "]" +
                    Suggestion(key, known));
      }
      const std::string* second = config.SecondSetting(spec.name, key);
      if (second != nullptr && !key_spec->repeatable)
        throw Error(*second + ": [" + spec.name + "] " + key + " is set twice");
      if (auto problem = key_spec->parse(value.text, options)) {
        throw Error(value.Where() + ": [" + spec.name + "] " + key + ": " + *problem +
                    " (accepted: " + key_spec->accepted + ")");
      }
    }
  }
  if (spec.check) {
    if (auto problem = spec.check(options)) {
      const std::string where = config.files().empty() ? "config" : config.files().back();
      throw Error(where + ": [" + spec.name + "] " + *problem);
    }
  }
}

}  // namespace config_detail
}  // namespace cylhon
