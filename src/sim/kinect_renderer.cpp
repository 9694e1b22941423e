#include "sim/kinect_renderer.h"

#include <embree3/rtcore.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

#include "core/error.h"
#include "sim/ir_return.h"
#include "sim/kinect_noise.h"

namespace cylhon {

const OptionsBinding<KinectOptions>& KinectOptionsBinding() {
  static const auto* binding = [] {
    auto* b = new OptionsBinding<KinectOptions>(
        "kinect", "Kinect v1 depth model (DESIGN 4.2); every effect can be switched off");
    b->Real("min_range_m", &KinectOptions::min_range_m, 0.0, 20.0, "no depth nearer than this (m)")
        .Real("max_range_m", &KinectOptions::max_range_m, 0.1, 20.0, "no depth farther than this (m)")
        .Flag("projector_shadow", &KinectOptions::projector_shadow,
              "invalid where the IR projector cannot see the hit")
        .Real("projector_baseline_m", &KinectOptions::projector_baseline_m, 0.001, 1.0,
              "projector offset along camera +x (m); b of d = f*b/z")
        .Flag("grazing_drop", &KinectOptions::grazing_drop, "drop hits seen at a grazing angle")
        .Real("max_incidence_deg", &KinectOptions::max_incidence_deg, 0.0, 90.0,
              "largest ray/normal angle that still gives a reading (deg)")
        .Flag("disparity_noise", &KinectOptions::disparity_noise, "Gaussian disparity noise")
        .Real("disparity_sigma_px", &KinectOptions::disparity_sigma_px, 0.0, 5.0,
              "sigma of the disparity noise (px); 0.05 + 1/8-px quantisation = sigma_z 1.425e-3 z^2")
        .Flag("quantisation", &KinectOptions::quantisation, "quantise the disparity")
        .Real("disparity_step_px", &KinectOptions::disparity_step_px, 0.001, 5.0,
              "disparity quantisation step (px)")
        .Flag("lateral_jitter", &KinectOptions::lateral_jitter, "sub-pixel Gaussian ray shift")
        .Real("lateral_sigma_px", &KinectOptions::lateral_sigma_px, 0.0, 5.0,
              "sigma of the ray shift along u and v (px)")
        .Real("interference_probability", &KinectOptions::interference_probability, 0.0, 1.0,
              "drop probability where another Kinect also sees the hit (0 = off)")
        .Flag("ir_return", &KinectOptions::ir_return,
              "no depth where too little IR returns: dark, far, oblique surfaces, glass, mirrors "
              "(docs/ir-return.md)")
        .Real("ir_r0", &KinectOptions::ir_r0, 1e-6, 1.0,
              "IR return: effective reflectance r*cos(incidence)*(z_ref/z)^2 at which half drop")
        .Real("ir_softness", &KinectOptions::ir_softness, 0.01, 10.0,
              "IR return: width of the drop probability's logistic in ln(effective reflectance)")
        .Real("ir_z_ref_m", &KinectOptions::ir_z_ref_m, 0.1, 20.0,
              "IR return: range of the effective reflectance's reference (m)")
        .Flag("shading", &KinectOptions::shading, "Lambert shading of the RGB")
        .Real("ambient", &KinectOptions::ambient, 0.0, 1.0, "ambient share of the RGB shading")
        .Int("depth_mm_max", &KinectOptions::depth_mm_max, 1, 65535,
             "depth above this is stored as 0 (mm)")
        .Check([](const KinectOptions& o) {
          return o.min_range_m >= o.max_range_m
                     ? std::string("min_range_m must be below max_range_m")
                     : std::string();
        });
    return b;
  }();
  return *binding;
}

int64_t KinectView::valid_count() const {
  return std::count_if(depth_mm.begin(), depth_mm.end(), [](uint16_t d) { return d != 0; });
}

namespace {

constexpr int kTile = 4;  // 4×4 pixel tiles = one 16-ray packet

RTCDevice SharedDevice() {
  static RTCDevice device = [] {
    RTCDevice d = rtcNewDevice("threads=1,verbose=0");
    if (d == nullptr) throw Error("embree: rtcNewDevice failed");
    return d;
  }();
  return device;
}

// The channels of the random draws (sim/kinect_noise.h); a Gaussian draw also uses channel + 4.
enum Channel : uint64_t { kJitter = 0, kDisparity = 1, kInterference = 2, kIrReturn = 3 };

// floor(x) for x in int's range without a libm call (x86-64's baseline has no rounding
// instruction); exact, so the texture weights are those of std::floor, bit for bit.
int Floor(float x) {
  const int truncated = static_cast<int>(x);
  return truncated - (x < static_cast<float>(truncated) ? 1 : 0);
}

int Wrap(int i, int n) {
  const int m = i % n;
  return m < 0 ? m + n : m;
}

__attribute__((always_inline)) inline Eigen::Vector3f SampleTexture(const Texture& texture, float u,
                                                                    float v) {
  // corner_uv is already V-flipped (assets.h): column = u·W, row = v·H, wrapped; bilinear.
  const float x = u * texture.width - 0.5f;
  const float y = v * texture.height - 0.5f;
  const int x0 = Floor(x), y0 = Floor(y);
  const float ax = x - static_cast<float>(x0), ay = y - static_cast<float>(y0);
  // The four texels, wrapped (the modulo only where a neighbour leaves the texture).
  const bool inside_x = x0 >= 0 && x0 + 1 < texture.width;
  const bool inside_y = y0 >= 0 && y0 + 1 < texture.height;
  const int cols[2] = {inside_x ? x0 : Wrap(x0, texture.width),
                       inside_x ? x0 + 1 : Wrap(x0 + 1, texture.width)};
  const int rows[2] = {inside_y ? y0 : Wrap(y0, texture.height),
                       inside_y ? y0 + 1 : Wrap(y0 + 1, texture.height)};
  Eigen::Vector3f result = Eigen::Vector3f::Zero();
  for (int dy = 0; dy < 2; ++dy) {
    for (int dx = 0; dx < 2; ++dx) {
      const float w = (dx ? ax : 1 - ax) * (dy ? ay : 1 - ay);
      const int col = cols[dx], row = rows[dy];
      const uint8_t* p = &texture.rgb[(static_cast<size_t>(row) * texture.width + col) * 3];
      result += w * Eigen::Vector3f(p[0], p[1], p[2]) / 255.0f;
    }
  }
  return result;
}

// Another Kinect of the platform, as the interference test needs it.
struct OtherKinect {
  Eigen::Matrix3f kinect_R_world;
  Eigen::Vector3f center;  // camera centre in the world
  Intrinsics intrinsics;
};

// Whether a hit (with its geometric normal, of any length and sign) is inside another Kinect's
// view and range, on the side of the surface that Kinect faces.
bool SeenByAnother(const Eigen::Vector3f& hit, const Eigen::Vector3f& normal,
                   const Eigen::Vector3f& camera_in_world, const std::vector<OtherKinect>& others,
                   const KinectOptions& options) {
  const float own_side = normal.dot(camera_in_world - hit);
  for (const OtherKinect& other : others) {
    const Eigen::Vector3f in_other = other.kinect_R_world * (hit - other.center);
    if (in_other.z() < options.min_range_m || in_other.z() > options.max_range_m) continue;
    const Intrinsics& k = other.intrinsics;
    const double u = k.fx * in_other.x() / in_other.z() + k.cx;
    const double v = k.fy * in_other.y() / in_other.z() + k.cy;
    if (u < -0.5 || v < -0.5 || u > k.width - 0.5 || v > k.height - 0.5) continue;
    if (own_side * normal.dot(other.center - hit) <= 0) continue;  // other sees the back side
    return true;
  }
  return false;
}

}  // namespace

struct KinectRenderer::Impl {
  const Scene* scene = nullptr;
  RTCScene rtc_scene = nullptr;
  int64_t triangles = 0;
  // Per mesh, per material: what it is made of for the IR return (sim/ir_return.h).
  std::vector<std::vector<IrSurface>> surfaces;

  // The material index of a triangle as Albedo() resolves it, -1 for the default material.
  int MaterialIndex(const Mesh& mesh, unsigned prim) const {
    if (prim < mesh.triangle_material.size()) {
      const int m = mesh.triangle_material[prim];
      if (m >= 0 && m < static_cast<int>(mesh.materials.size())) return m;
    }
    return mesh.materials.empty() ? -1 : 0;
  }

  IrSurface Surface(int mesh_index, unsigned prim) const {
    const int m = MaterialIndex(scene->meshes[mesh_index], prim);
    return m < 0 ? IrSurface::kDiffuse : surfaces[mesh_index][m];
  }

  // Whether the IR return drops lane `lane`'s hit (sim/ir_return.h) for the uniform `draw`. Out of
  // line and recomputing the albedo and incidence from the packet, so that the tile loop's code is
  // what it is without the model (inlined there, the model's code slows every view by ~3 %).
  __attribute__((noinline)) bool IrDrops(const RTCRayHit16& packet, int lane,
                                         const IrReturnModel& model, double draw) const {
    const int mesh = static_cast<int>(packet.hit.geomID[lane]);
    const unsigned prim = packet.hit.primID[lane];
    const Eigen::Vector3f albedo = Albedo(mesh, prim, packet.hit.u[lane], packet.hit.v[lane]);
    const Eigen::Vector3f dir(packet.ray.dir_x[lane], packet.ray.dir_y[lane],
                              packet.ray.dir_z[lane]);
    const Eigen::Vector3f normal(packet.hit.Ng_x[lane], packet.hit.Ng_y[lane],
                                 packet.hit.Ng_z[lane]);
    const float normal_norm = normal.norm();
    const float cos_incidence =
        normal_norm > 0 ? std::abs(normal.dot(dir)) / (normal_norm * dir.norm()) : 1.0f;
    return IrReturnDrops(model, IrReflectance(Surface(mesh, prim), albedo), cos_incidence,
                         packet.ray.tfar[lane], draw);
  }

  // Inlined into Render() as it is without the IR return (IrDrops() has its own copy).
  __attribute__((always_inline)) Eigen::Vector3f Albedo(int mesh_index, unsigned prim, float bu,
                                                        float bv) const {
    const Mesh& mesh = scene->meshes[mesh_index];
    const Material* material = nullptr;
    static const Material kDefault;
    if (prim < mesh.triangle_material.size()) {
      const int m = mesh.triangle_material[prim];
      if (m >= 0 && m < static_cast<int>(mesh.materials.size())) material = &mesh.materials[m];
    }
    if (material == nullptr) material = mesh.materials.empty() ? &kDefault : &mesh.materials[0];
    if (material->texture >= 0 && material->texture < static_cast<int>(mesh.textures.size()) &&
        mesh.corner_uv.size() >= 3 * (prim + 1)) {
      const Texture& texture = mesh.textures[material->texture];
      if (texture.width > 0 && texture.height > 0) {
        const Eigen::Vector2f uv = (1 - bu - bv) * mesh.corner_uv[3 * prim] +
                                   bu * mesh.corner_uv[3 * prim + 1] + bv * mesh.corner_uv[3 * prim + 2];
        return SampleTexture(texture, uv.x(), uv.y());
      }
    }
    return material->diffuse_rgb;
  }
};

KinectRenderer::KinectRenderer(const Scene& scene) : impl_(std::make_unique<Impl>()) {
  impl_->scene = &scene;
  RTCDevice device = SharedDevice();
  impl_->rtc_scene = rtcNewScene(device);
  for (const Mesh& mesh : scene.meshes) {
    std::vector<IrSurface> surfaces;
    for (const Material& material : mesh.materials) {
      surfaces.push_back(ClassifyIrSurface(material.name, material.opacity));
    }
    impl_->surfaces.push_back(std::move(surfaces));
  }
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    const Mesh& mesh = scene.meshes[i];
    if (mesh.triangles.empty() || mesh.vertices.empty()) continue;
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
        mesh.vertices.size()));
    for (size_t v = 0; v < mesh.vertices.size(); ++v) {
      vertices[3 * v] = mesh.vertices[v].x();
      vertices[3 * v + 1] = mesh.vertices[v].y();
      vertices[3 * v + 2] = mesh.vertices[v].z();
    }
    auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
        mesh.triangles.size()));
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
      for (int k = 0; k < 3; ++k) {
        const int index = mesh.triangles[t][k];
        CYLHON_CHECK(index >= 0 && index < static_cast<int>(mesh.vertices.size()));
        indices[3 * t + k] = static_cast<unsigned>(index);
      }
    }
    rtcCommitGeometry(geometry);
    rtcAttachGeometryByID(impl_->rtc_scene, geometry, static_cast<unsigned>(i));
    rtcReleaseGeometry(geometry);
    impl_->triangles += static_cast<int64_t>(mesh.triangles.size());
  }
  rtcCommitScene(impl_->rtc_scene);
}

KinectRenderer::~KinectRenderer() {
  if (impl_ && impl_->rtc_scene) rtcReleaseScene(impl_->rtc_scene);
}

int64_t KinectRenderer::triangle_count() const { return impl_->triangles; }

KinectView KinectRenderer::Render(const KinectPose& kinect,
                                  const std::vector<KinectPose>& other_kinects,
                                  const KinectOptions& options, uint64_t seed) const {
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  const Intrinsics& K = kinect.intrinsics;
  const int width = K.width, height = K.height;
  KinectView view;
  view.width = width;
  view.height = height;
  view.depth_mm.assign(static_cast<size_t>(width) * height, 0);
  view.rgb.assign(static_cast<size_t>(width) * height * 3, 0);
  view.mesh_index.assign(static_cast<size_t>(width) * height, -1);
  view.true_depth_m.assign(static_cast<size_t>(width) * height, 0.0f);

  const Eigen::Matrix3f world_R_kinect = kinect.world_from_kinect.RotationMatrix().cast<float>();
  const Eigen::Vector3f camera_in_world = kinect.world_from_kinect.translation.cast<float>();
  const Eigen::Vector3f projector_in_world =
      (kinect.world_from_kinect * Eigen::Vector3d(options.projector_baseline_m, 0, 0)).cast<float>();
  const double fb = K.fx * options.projector_baseline_m;  // d_px = f·b/z
  const float cos_max_incidence = static_cast<float>(std::cos(options.max_incidence_deg * M_PI / 180));

  std::vector<OtherKinect> others;
  for (const KinectPose& other : other_kinects) {
    others.push_back({other.world_from_kinect.RotationMatrix().transpose().cast<float>(),
                      other.world_from_kinect.translation.cast<float>(), other.intrinsics});
  }

  RTCIntersectContext context;
  alignas(64) RTCRayHit16 packet;
  alignas(64) RTCRay16 shadow{};  // zeros in the lanes never set: Embree's asserts check every lane
  alignas(64) int valid[16];
  alignas(64) int shadow_valid[16];
  alignas(64) int32_t pixel_of_lane[16];
  alignas(64) float jitter_u[16], jitter_v[16], disparity_draw[16];
  alignas(64) double interference_draw[16], ir_draw[16];
  static_assert(kNoiseLanes == 16);
  const bool jitter = options.lateral_jitter && options.lateral_sigma_px > 0;
  const bool interference = options.interference_probability > 0 && !others.empty();
  const bool disparity_noise = options.disparity_noise && options.disparity_sigma_px > 0;
  const bool ir_return = options.ir_return;
  const IrReturnModel ir_model{options.ir_r0, options.ir_softness, options.ir_z_ref_m};
  Eigen::Vector3f hit_of_lane[16];
  bool candidate[16];

  for (int tile_v = 0; tile_v < height; tile_v += kTile) {
    for (int tile_u = 0; tile_u < width; tile_u += kTile) {
      // ---- primary rays: unbounded (RGB sees past the depth range); ray cam-z = 1, so t = z ----
      for (int lane = 0; lane < 16; ++lane) {
        const int u = tile_u + lane % kTile, v = tile_v + lane / kTile;
        valid[lane] = (u < width && v < height) ? -1 : 0;
        pixel_of_lane[lane] = valid[lane] ? v * width + u : -1;
      }
      if (jitter) NoiseGaussians(seed, pixel_of_lane, kJitter, jitter_u, jitter_v);
      for (int lane = 0; lane < 16; ++lane) {
        const int u = tile_u + lane % kTile, v = tile_v + lane / kTile;
        double pu = u, pv = v;
        if (valid[lane] && jitter) {
          pu += options.lateral_sigma_px * jitter_u[lane];
          pv += options.lateral_sigma_px * jitter_v[lane];
        }
        const Eigen::Vector3f dir_in_kinect(static_cast<float>((pu - K.cx) / K.fx),
                                            static_cast<float>((pv - K.cy) / K.fy), 1.0f);
        const Eigen::Vector3f dir = world_R_kinect * dir_in_kinect;
        packet.ray.org_x[lane] = camera_in_world.x();
        packet.ray.org_y[lane] = camera_in_world.y();
        packet.ray.org_z[lane] = camera_in_world.z();
        packet.ray.dir_x[lane] = dir.x();
        packet.ray.dir_y[lane] = dir.y();
        packet.ray.dir_z[lane] = dir.z();
        packet.ray.tnear[lane] = 0.0f;
        packet.ray.tfar[lane] = std::numeric_limits<float>::infinity();
        packet.ray.time[lane] = 0.0f;
        packet.ray.mask[lane] = 0xFFFFFFFFu;
        packet.ray.id[lane] = lane;
        packet.ray.flags[lane] = 0;
        packet.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
        packet.hit.instID[0][lane] = RTC_INVALID_GEOMETRY_ID;
      }
      // A tile's rays are coherent: Embree's coherent packet traversal makes a `scenes` view 1.44×
      // faster (sim_bench). Its triangle test rounds t, u, v differently from the incoherent one in
      // the last bit: a ray through the shared edge of two triangles can take the other one
      // (docs/speed.md).
      rtcInitIntersectContext(&context);
      context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      rtcIntersect16(valid, impl_->rtc_scene, &context, &packet);

      // ---- per hit: shading, range, grazing; set up the projector shadow rays ----
      for (int lane = 0; lane < 16; ++lane) {
        candidate[lane] = false;
        shadow_valid[lane] = 0;
        if (!valid[lane] || packet.hit.geomID[lane] == RTC_INVALID_GEOMETRY_ID) continue;
        const int pixel = pixel_of_lane[lane];
        const int mesh = static_cast<int>(packet.hit.geomID[lane]);
        const float t = packet.ray.tfar[lane];
        const Eigen::Vector3f dir(packet.ray.dir_x[lane], packet.ray.dir_y[lane],
                                  packet.ray.dir_z[lane]);
        const Eigen::Vector3f hit = camera_in_world + t * dir;
        Eigen::Vector3f normal(packet.hit.Ng_x[lane], packet.hit.Ng_y[lane], packet.hit.Ng_z[lane]);
        const float normal_norm = normal.norm();
        const float cos_incidence =
            normal_norm > 0 ? std::abs(normal.dot(dir)) / (normal_norm * dir.norm()) : 1.0f;
        if (normal_norm > 0) normal /= normal_norm;
        if (normal.dot(dir) > 0) normal = -normal;  // facing the camera
        view.mesh_index[pixel] = mesh;
        view.true_depth_m[pixel] = t;

        Eigen::Vector3f albedo = impl_->Albedo(mesh, packet.hit.primID[lane], packet.hit.u[lane],
                                               packet.hit.v[lane]);
        const float shade = options.shading ? static_cast<float>(options.ambient +
                                                                 (1 - options.ambient) * cos_incidence)
                                            : 1.0f;
        for (int c = 0; c < 3; ++c) {
          view.rgb[3 * pixel + c] =
              static_cast<uint8_t>(std::clamp(albedo[c] * shade * 255.0f + 0.5f, 0.0f, 255.0f));
        }

        if (t < options.min_range_m || t > options.max_range_m) continue;
        if (options.grazing_drop && cos_incidence < cos_max_incidence) continue;
        candidate[lane] = true;
        hit_of_lane[lane] = hit;
        if (options.projector_shadow) {
          Eigen::Vector3f to_projector = projector_in_world - hit;
          const float distance = to_projector.norm();
          to_projector /= distance;
          const Eigen::Vector3f origin = hit + 1e-4f * normal;
          shadow.org_x[lane] = origin.x();
          shadow.org_y[lane] = origin.y();
          shadow.org_z[lane] = origin.z();
          shadow.dir_x[lane] = to_projector.x();
          shadow.dir_y[lane] = to_projector.y();
          shadow.dir_z[lane] = to_projector.z();
          shadow.tnear[lane] = 1e-3f;
          shadow.tfar[lane] = distance - 1e-3f;
          shadow.time[lane] = 0.0f;
          shadow.mask[lane] = 0xFFFFFFFFu;
          shadow.id[lane] = lane;
          shadow.flags[lane] = 0;
          shadow_valid[lane] = -1;
        }
      }
      if (options.projector_shadow) {
        bool any = false;
        for (int lane = 0; lane < 16; ++lane) any = any || shadow_valid[lane];
        if (any) {
          rtcInitIntersectContext(&context);
          rtcOccluded16(shadow_valid, impl_->rtc_scene, &context, &shadow);
          for (int lane = 0; lane < 16; ++lane) {
            if (shadow_valid[lane] && shadow.tfar[lane] < 0) candidate[lane] = false;  // -inf: occluded
          }
        }
      }

      // ---- interference, disparity noise and quantisation ----
      if (std::none_of(candidate, candidate + 16, [](bool c) { return c; })) continue;
      if (interference) NoiseUniforms(seed, pixel_of_lane, kInterference, interference_draw);
      if (ir_return) NoiseUniforms(seed, pixel_of_lane, kIrReturn, ir_draw);
      if (disparity_noise) NoiseGaussians(seed, pixel_of_lane, kDisparity, disparity_draw, nullptr);
      for (int lane = 0; lane < 16; ++lane) {
        if (!candidate[lane]) continue;
        const int pixel = pixel_of_lane[lane];
        // Interference: the draw first, as the geometric test matters only for the share of pixels
        // the draw would drop (the same pixels are dropped as with the test first).
        if (interference && interference_draw[lane] < options.interference_probability &&
            SeenByAnother(hit_of_lane[lane],
                          Eigen::Vector3f(packet.hit.Ng_x[lane], packet.hit.Ng_y[lane],
                                          packet.hit.Ng_z[lane]),
                          camera_in_world, others, options)) {
          continue;
        }
        if (ir_return && impl_->IrDrops(packet, lane, ir_model, ir_draw[lane])) continue;
        double z = view.true_depth_m[pixel];
        double disparity = fb / z;
        if (disparity_noise) disparity += options.disparity_sigma_px * disparity_draw[lane];
        if (options.quantisation) {
          disparity = std::round(disparity / options.disparity_step_px) * options.disparity_step_px;
        }
        if (disparity <= 0) continue;
        z = fb / disparity;
        const long mm = std::lround(z * 1000.0);
        if (mm <= 0 || mm > options.depth_mm_max) continue;
        view.depth_mm[pixel] = static_cast<uint16_t>(mm);
      }
    }
  }
  return view;
}

}  // namespace cylhon
