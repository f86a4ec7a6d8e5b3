// The Renderer: one ray per pixel centre, primitive by primitive over each primitive's
// screen-space box (its bounding sphere's projection), nearest hit kept in a z-buffer; a mesh
// hand's triangles rasterised into the same z-buffer; then one pass writes depth, shaded colour
// and labels.
#include "hotrack/render.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/mesh_hand_impl.h"
#include "sim/mesh_hand_pose.h"
#include "sim/render_mesh.h"
#include "sim/render_primitives.h"
#include "sim/render_scene.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

namespace {
// Share of the albedo lit whatever the angle, so surfaces seen edge-on are dark, not black.
constexpr float kAmbient = 0.2f;
constexpr double kMaxDepthUnits = 65535.0;
}  // namespace

struct Renderer::Impl {
  CameraIntrinsics camera;
  std::vector<double> ray_x;  // (u − cx) / fx per column: the ray through (u, v) is (x, y, 1)
  std::vector<double> ray_y;  // (v − cy) / fy per row
  std::vector<double> z;      // nearest hit so far, +inf for none
  std::vector<float> shade;   // cosine between the surface normal and the ray back to the camera
  // Index of the nearest primitive, −1 for none; primitives.size() + label for the mesh hand.
  std::vector<int> owner;
  std::vector<internal::RenderPrimitive> primitives;
  HandKinematics kinematics;
  // The mesh hand's pose and posed vertices, reused frame after frame.
  internal::MeshSkinTransforms mesh_transforms;
  std::vector<Eigen::Vector3d> mesh_vertices;
  std::vector<Eigen::Vector3d> mesh_normals;

  void rasterise(const internal::RenderPrimitive& p, int index);
  void rasteriseMesh(const MeshHand& hand);
  void resolve(const RenderScene& scene, RgbdFrame* frame, std::vector<std::uint8_t>* labels) const;
};

void Renderer::Impl::rasterise(const internal::RenderPrimitive& p, int index) {
  int u0 = 0, u1 = camera.width - 1, v0 = 0, v1 = camera.height - 1;
  if (p.bound_radius >= 0 &&
      !internal::screenBox(camera, p.bound_centre, p.bound_radius, &u0, &u1, &v0, &v1))
    return;
  internal::RayHit hit;
  for (int v = v0; v <= v1; ++v) {
    const std::size_t row = std::size_t(v) * std::size_t(camera.width);
    for (int u = u0; u <= u1; ++u) {
      const std::size_t i = row + std::size_t(u);
      const Eigen::Vector3d ray(ray_x[u], ray_y[v], 1.0);
      if (!internal::intersect(p, ray, z[i], &hit)) continue;
      z[i] = hit.z;
      owner[i] = index;
      shade[i] = float(std::abs(hit.normal.dot(ray)) / ray.norm());
    }
  }
}

void Renderer::Impl::rasteriseMesh(const MeshHand& hand) {
  const internal::MeshHandAccess::Impl& mesh = internal::MeshHandAccess::impl(hand);
  internal::retargetMeshHand(mesh.rig, kinematics, &mesh_transforms);
  internal::skinMeshHand(mesh.mesh, mesh_transforms, &mesh_vertices, &mesh_normals);
  internal::rasteriseTriangles(camera, mesh_vertices, mesh_normals, mesh.mesh.triangles,
                               mesh.mesh.triangle_labels, int(primitives.size()),
                               {z.data(), shade.data(), owner.data()});
}

void Renderer::Impl::resolve(const RenderScene& scene, RgbdFrame* frame,
                             std::vector<std::uint8_t>* labels) const {
  const std::size_t n = z.size();
  std::uint16_t* depth = frame->depthData();
  std::uint8_t* color = frame->colorData();
  std::uint8_t* label = labels ? labels->data() : nullptr;
  for (std::size_t i = 0; i < n; ++i) {
    // Beyond the 16-bit range (or rounded to 0) the sensor has no reading: treated as a miss
    // everywhere, so that labels and depth always agree.
    if (owner[i] < 0 || !(z[i] >= 0.5 && z[i] < kMaxDepthUnits + 0.5)) {
      depth[i] = 0;
      color[3 * i] = color[3 * i + 1] = color[3 * i + 2] = 0;
      if (label) label[i] = 0;
      continue;
    }
    const std::size_t k = std::size_t(owner[i]);
    const bool mesh = k >= primitives.size();
    depth[i] = static_cast<std::uint16_t>(z[i] + 0.5);  // round half up; z is in range
    const float light = kAmbient + (1.0f - kAmbient) * shade[i];
    for (int c = 0; c < 3; ++c) {
      const float albedo = mesh ? float(scene.skin_bgr[c]) : primitives[k].albedo[c];
      color[3 * i + c] = static_cast<std::uint8_t>(std::min(255.0f, albedo * light + 0.5f));
    }
    if (label) label[i] = mesh ? std::uint8_t(k - primitives.size()) : primitives[k].label;
  }
}

Expected<Renderer> Renderer::create(const CameraIntrinsics& camera) {
  HOTRACK_RETURN_IF_ERROR(camera.validate());
  auto impl = std::make_unique<Impl>();
  impl->camera = camera;
  impl->ray_x.resize(std::size_t(camera.width));
  impl->ray_y.resize(std::size_t(camera.height));
  for (int u = 0; u < camera.width; ++u) impl->ray_x[u] = (u - camera.cx) / camera.fx;
  for (int v = 0; v < camera.height; ++v) impl->ray_y[v] = (v - camera.cy) / camera.fy;
  const std::size_t n = std::size_t(camera.width) * std::size_t(camera.height);
  impl->z.resize(n);
  impl->shade.resize(n);
  impl->owner.resize(n);
  return Renderer(std::move(impl));
}

Renderer::Renderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;
Renderer::~Renderer() = default;

const CameraIntrinsics& Renderer::camera() const { return impl_->camera; }

Status Renderer::render(const RenderScene& scene, RgbdFrame* frame,
                        std::vector<std::uint8_t>* labels) {
  if (frame == nullptr) return invalidArgument("Renderer::render: frame is null");
  Impl& m = *impl_;
  HOTRACK_RETURN_IF_ERROR(internal::buildScenePrimitives(scene, &m.kinematics, &m.primitives));
  std::fill(m.z.begin(), m.z.end(), std::numeric_limits<double>::infinity());
  std::fill(m.owner.begin(), m.owner.end(), -1);
  for (std::size_t k = 0; k < m.primitives.size(); ++k) m.rasterise(m.primitives[k], int(k));
  if (scene.hand_mesh != nullptr) m.rasteriseMesh(*scene.hand_mesh);
  frame->resize(m.camera.width, m.camera.height, true);
  frame->depth_scale_mm = 1.0;
  if (labels) labels->resize(m.z.size());
  m.resolve(scene, frame, labels);
  return Status();
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
