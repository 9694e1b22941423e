#include "body/mh_files.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "core/error.h"

namespace cylhon::body {
namespace {

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open (MakeHuman data; see data/makehuman/PROVENANCE.md)");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string DirectoryOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

/// Splits text into lines without copying the whole file twice.
std::vector<std::string_view> Lines(const std::string& text) {
  std::vector<std::string_view> lines;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    size_t stop = end;
    if (stop > start && text[stop - 1] == '\r') --stop;
    lines.emplace_back(text.data() + start, stop - start);
    start = end + 1;
  }
  return lines;
}

std::vector<std::string_view> Tokens(std::string_view line) {
  std::vector<std::string_view> tokens;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
    if (j > i) tokens.push_back(line.substr(i, j - i));
    i = j;
  }
  return tokens;
}

[[noreturn]] void Malformed(const std::string& path, size_t line, const std::string& what) {
  throw Error(path + ":" + std::to_string(line + 1) + ": " + what);
}

double Number(std::string_view token, const std::string& path, size_t line) {
  std::string text(token);
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || errno == ERANGE)
    Malformed(path, line, "expected a number, got '" + text + "'");
  return value;
}

int Index(std::string_view token, const std::string& path, size_t line) {
  const double value = Number(token, path, line);
  if (value < 0 || value != static_cast<int>(value))
    Malformed(path, line, "expected a vertex index, got '" + std::string(token) + "'");
  return static_cast<int>(value);
}

/// OBJ face corner "v/vt/vn" -> 0-based v.
int Corner(std::string_view token, const std::string& path, size_t line) {
  const size_t slash = token.find('/');
  const int index = Index(token.substr(0, slash), path, line);
  if (index < 1) Malformed(path, line, "face index below 1");
  return index - 1;
}

nlohmann::json ReadJson(const std::string& path) {
  try {
    return nlohmann::json::parse(ReadText(path));
  } catch (const nlohmann::json::exception& e) {
    throw Error(path + ": not valid JSON (" + e.what() + ")");
  }
}

}  // namespace

QuadMesh ReadQuadObj(const std::string& path) {
  const std::string text = ReadText(path);
  QuadMesh mesh;
  int group = -1;
  const auto lines = Lines(text);
  for (size_t n = 0; n < lines.size(); ++n) {
    const std::string_view line = lines[n];
    if (line.size() < 2) continue;
    if (line[0] == 'v' && line[1] == ' ') {
      const auto tokens = Tokens(line);
      if (tokens.size() < 4) Malformed(path, n, "a vertex needs x y z");
      mesh.vertices.emplace_back(Number(tokens[1], path, n), Number(tokens[2], path, n),
                                 Number(tokens[3], path, n));
    } else if (line[0] == 'g' && line[1] == ' ') {
      mesh.groups.emplace_back(line.substr(2));
      group = static_cast<int>(mesh.groups.size()) - 1;
    } else if (line[0] == 'f' && line[1] == ' ') {
      const auto tokens = Tokens(line);
      if (tokens.size() != 5 && tokens.size() != 4)
        Malformed(path, n, "expected a quad or triangle face");
      std::array<int, 4> quad;
      for (size_t k = 0; k < 4; ++k)
        quad[k] = Corner(tokens[std::min(k + 1, tokens.size() - 1)], path, n);
      mesh.quads.push_back(quad);
      mesh.quad_group.push_back(group);
    }
  }
  for (const auto& quad : mesh.quads)
    for (int v : quad)
      if (v >= static_cast<int>(mesh.vertices.size()))
        throw Error(path + ": face index " + std::to_string(v + 1) + " beyond the " +
                    std::to_string(mesh.vertices.size()) + " vertices");
  if (mesh.quads.empty()) throw Error(path + ": no faces");
  return mesh;
}

Target ReadTarget(const std::string& path) {
  const std::string text = ReadText(path);
  Target target;
  const auto lines = Lines(text);
  for (size_t n = 0; n < lines.size(); ++n) {
    if (lines[n].empty() || lines[n][0] == '#') continue;
    const auto tokens = Tokens(lines[n]);
    if (tokens.size() != 4) continue;  // as MakeHuman: lines without exactly 4 tokens are skipped
    target.vertex.push_back(Index(tokens[0], path, n));
    target.delta.emplace_back(Number(tokens[1], path, n), Number(tokens[2], path, n),
                              Number(tokens[3], path, n));
  }
  return target;
}

SkeletonFile ReadSkeleton(const std::string& path) {
  const nlohmann::json json = ReadJson(path);
  SkeletonFile skeleton;
  try {
    std::map<std::string, SkeletonFile::Bone> bones;
    for (const auto& [name, bone] : json.at("bones").items()) {
      SkeletonFile::Bone b;
      b.name = name;
      b.parent = bone.at("parent").is_null() ? "" : bone.at("parent").get<std::string>();
      b.head_joint = bone.at("head").get<std::string>();
      b.tail_joint = bone.at("tail").get<std::string>();
      bones[name] = b;
    }
    for (const auto& [name, vertices] : json.at("joints").items())
      skeleton.joint_vertices[name] = vertices.get<std::vector<int>>();
    // Parents before children: repeated passes over the (name-sorted) bones.
    std::map<std::string, bool> placed;
    while (skeleton.bones.size() < bones.size()) {
      const size_t before = skeleton.bones.size();
      for (const auto& [name, bone] : bones) {
        if (placed[name]) continue;
        if (bone.parent.empty() || placed[bone.parent]) {
          skeleton.bones.push_back(bone);
          placed[name] = true;
        }
      }
      if (skeleton.bones.size() == before)
        throw Error(path + ": bone parents form a cycle or name unknown bones");
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(path + ": not a MakeHuman skeleton (" + e.what() + ")");
  }
  for (const auto& bone : skeleton.bones)
    for (const auto& joint : {bone.head_joint, bone.tail_joint})
      if (skeleton.joint_vertices.count(joint) == 0)
        throw Error(path + ": bone " + bone.name + " names joint " + joint + " that is not listed");
  return skeleton;
}

WeightsFile ReadWeights(const std::string& path) {
  const nlohmann::json json = ReadJson(path);
  WeightsFile weights;
  try {
    for (const auto& [bone, pairs] : json.at("weights").items()) {
      auto& list = weights[bone];
      for (const auto& pair : pairs)
        list.emplace_back(pair.at(0).get<int>(), pair.at(1).get<float>());
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(path + ": not a MakeHuman weights file (" + e.what() + ")");
  }
  return weights;
}

BvhFile ReadBvh(const std::string& path) {
  const std::string text = ReadText(path);
  std::istringstream in(text);
  BvhFile bvh;
  std::vector<int> stack;  // open joints (-2 for an End Site)
  std::string word;
  int pending = -1;
  size_t channel_count = 0;
  auto fail = [&](const std::string& what) -> void { throw Error(path + ": " + what); };
  in >> word;
  if (word != "HIERARCHY") fail("not a BVH file (no HIERARCHY)");
  while (in >> word) {
    if (word == "ROOT" || word == "JOINT") {
      BvhFile::Joint joint;
      if (!std::getline(in, joint.name)) fail("joint without a name");
      joint.name.erase(0, joint.name.find_first_not_of(" \t"));
      joint.name.erase(joint.name.find_last_not_of(" \t\r") + 1);
      joint.parent = stack.empty() ? -1 : stack.back();
      if (joint.parent == -2) fail("joint inside an End Site");
      bvh.joints.push_back(joint);
      pending = static_cast<int>(bvh.joints.size()) - 1;
      if (joint.parent >= 0) bvh.joints[joint.parent].children.push_back(pending);
    } else if (word == "End") {
      in >> word;  // "Site"
      pending = -2;
    } else if (word == "{") {
      if (pending == -1) fail("'{' without a joint");
      stack.push_back(pending);
      pending = -1;
    } else if (word == "}") {
      if (stack.empty()) fail("unbalanced '}'");
      stack.pop_back();
    } else if (word == "OFFSET") {
      Eigen::Vector3d offset;
      if (!(in >> offset.x() >> offset.y() >> offset.z())) fail("OFFSET needs 3 numbers");
      if (!stack.empty() && stack.back() >= 0) bvh.joints[stack.back()].offset = offset;
    } else if (word == "CHANNELS") {
      size_t count = 0;
      if (!(in >> count) || count > 6 || stack.empty() || stack.back() < 0) fail("bad CHANNELS");
      auto& joint = bvh.joints[stack.back()];
      joint.channels.resize(count);
      for (auto& channel : joint.channels) in >> channel;
      channel_count += count;
    } else if (word == "MOTION") {
      break;
    } else {
      fail("unexpected '" + word + "' in HIERARCHY");
    }
  }
  if (bvh.joints.empty() || !stack.empty()) fail("no joints or unbalanced braces");
  // MOTION: Frames: N / Frame Time: t / frame 0's values.
  while (in >> word && word != "Time:") {
  }
  double frame_time = 0;
  if (!(in >> frame_time)) fail("no Frame Time");
  for (auto& joint : bvh.joints) {
    joint.values.resize(joint.channels.size());
    for (auto& value : joint.values)
      if (!(in >> value))
        fail("frame 0 has fewer than the " + std::to_string(channel_count) + " channel values");
  }
  return bvh;
}

ClothFile ReadCloth(const std::string& path) {
  const std::string text = ReadText(path);
  const std::string dir = DirectoryOf(path);
  ClothFile cloth;
  enum { kHeader, kVerts, kDelete } section = kHeader;
  const auto lines = Lines(text);
  for (size_t n = 0; n < lines.size(); ++n) {
    if (lines[n].empty() || lines[n][0] == '#') continue;
    const auto tokens = Tokens(lines[n]);
    if (tokens.empty()) continue;
    const std::string key(tokens[0]);
    if (section == kVerts && key[0] != '-' && (std::isdigit(static_cast<unsigned char>(key[0])))) {
      ClothFile::Ref ref;
      if (tokens.size() == 1) {
        ref.vertex = {Index(tokens[0], path, n), 0, 0};
        ref.single = true;
      } else if (tokens.size() == 9) {
        for (int k = 0; k < 3; ++k) {
          ref.vertex[k] = Index(tokens[k], path, n);
          ref.weight[k] = static_cast<float>(Number(tokens[3 + k], path, n));
          ref.offset[k] = static_cast<float>(Number(tokens[6 + k], path, n));
        }
      } else {
        Malformed(path, n, "a verts line has 1 or 9 values");
      }
      cloth.refs.push_back(ref);
      continue;
    }
    if (section == kDelete && (std::isdigit(static_cast<unsigned char>(key[0])) || key == "-")) {
      for (size_t k = 0; k < tokens.size(); ++k) {
        if (tokens[k] == "-") {
          if (k == 0 || k + 1 >= tokens.size() || cloth.delete_vertices.empty())
            Malformed(path, n, "a range needs 'a - b'");
          const int from = cloth.delete_vertices.back() + 1;
          const int to = Index(tokens[++k], path, n);
          for (int v = from; v <= to; ++v) cloth.delete_vertices.push_back(v);
        } else {
          cloth.delete_vertices.push_back(Index(tokens[k], path, n));
        }
      }
      continue;
    }
    // Keys may follow "verts 0" before the data (short04 has its "material" there): they do not end
    // the section; only the next section keyword does.
    if (key == "verts") {
      section = kVerts;
    } else if (key == "delete_verts") {
      section = kDelete;
    } else if (key == "name" && tokens.size() > 1) {
      cloth.name = std::string(tokens[1]);
    } else if (key == "obj_file" && tokens.size() > 1) {
      cloth.obj_file = dir + "/" + std::string(tokens[1]);
    } else if (key == "vertexboneweights_file" && tokens.size() > 1) {
      cloth.weights_file = dir + "/" + std::string(tokens[1]);
    } else if (key == "z_depth" && tokens.size() > 1) {
      cloth.z_depth = Index(tokens[1], path, n);
    } else if ((key == "x_scale" || key == "y_scale" || key == "z_scale") && tokens.size() == 4) {
      auto& scale = cloth.scale[key[0] - 'x'];
      scale.vertex_a = Index(tokens[1], path, n);
      scale.vertex_b = Index(tokens[2], path, n);
      scale.reference = Number(tokens[3], path, n);
      if (scale.reference <= 0) Malformed(path, n, key + " reference must be positive");
    }
  }
  if (cloth.obj_file.empty()) throw Error(path + ": no obj_file");
  if (cloth.refs.empty()) throw Error(path + ": no verts section");
  std::sort(cloth.delete_vertices.begin(), cloth.delete_vertices.end());
  cloth.delete_vertices.erase(
      std::unique(cloth.delete_vertices.begin(), cloth.delete_vertices.end()),
      cloth.delete_vertices.end());
  return cloth;
}

Eigen::Vector3f ThumbColour(const std::string& path, int part) {
  const cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (image.empty()) throw Error(path + ": cannot read the thumbnail PNG");
  // Opaque pixels; thumbnails without alpha count every pixel that is not near-white background.
  std::vector<int> rows;
  std::vector<std::array<uint8_t, 3>> pixels;
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c) {
      uint8_t b, g, red, alpha = 255;
      if (image.channels() == 4) {
        const auto p = image.at<cv::Vec4b>(r, c);
        b = p[0], g = p[1], red = p[2], alpha = p[3];
      } else if (image.channels() == 3) {
        const auto p = image.at<cv::Vec3b>(r, c);
        b = p[0], g = p[1], red = p[2];
      } else {
        b = g = red = image.at<uint8_t>(r, c);
      }
      if (alpha < 128) continue;
      if (image.channels() != 4 && b > 240 && g > 240 && red > 240) continue;
      rows.push_back(r);
      pixels.push_back({red, g, b});
    }
  if (pixels.empty()) return Eigen::Vector3f(0.5f, 0.5f, 0.5f);
  std::vector<int> sorted_rows = rows;
  std::sort(sorted_rows.begin(), sorted_rows.end());
  const int middle_row = sorted_rows[sorted_rows.size() / 2];
  Eigen::Vector3f colour;
  for (int channel = 0; channel < 3; ++channel) {
    std::vector<uint8_t> values;
    for (size_t i = 0; i < pixels.size(); ++i)
      if (part == 0 || (part == 1 && rows[i] < middle_row) || (part == 2 && rows[i] >= middle_row))
        values.push_back(pixels[i][channel]);
    if (values.empty()) return Eigen::Vector3f(0.5f, 0.5f, 0.5f);
    std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
    colour[channel] = values[values.size() / 2] / 255.0f;
  }
  return colour;
}

}  // namespace cylhon::body
