// The renderer's geometric primitives and their ray intersections. Every ray starts at the
// camera centre (the origin of the camera frame) and has the direction (x', y', 1) of its
// pixel, so the ray parameter of a hit IS its depth z along the optical axis: no division and
// no conversion between distance and depth anywhere. Private to src/sim.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "hotrack/camera.h"
#include "hotrack/pose.h"

namespace hotrack::internal {

enum class PrimitiveKind : std::uint8_t {
  kSphere,     // centre a, radius ra
  kRoundCone,  // the convex hull of the spheres (a, ra) and (b, rb), seen through `linear`
  kBox,        // centre a, rotation cam_from_local, half extents
  kCylinder,   // centre a, rotation, axis along local z, half = (radius, half height, -)
  kSlab,       // the two faces of a prism of half thickness ra over a convex polygon
  kPlane,      // normal a (unit), offset ra: points p with a·p = ra
};

/// Most polygon corners a slab can have (the palm uses 7).
inline constexpr int kMaxSlabCorners = 8;

/// One primitive, with everything that depends only on the primitive (not on the pixel)
/// computed once by its make* function, so the per-pixel test is a handful of dot products.
struct RenderPrimitive {
  PrimitiveKind kind = PrimitiveKind::kSphere;
  std::uint8_t label = 0;                                  // PartLabel value
  std::array<float, 3> albedo{{1, 1, 1}};                  // BGR, 0–255
  Eigen::Vector3d bound_centre = Eigen::Vector3d::Zero();  // bounding sphere, camera frame
  double bound_radius = 0;                                 // < 0: unbounded (planes)

  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double ra = 0;
  double rb = 0;
  // Box, cylinder: cam_from_local. Slab: columns = polygon x axis, y axis, normal.
  // Round cone: `linear` maps camera space to the space where the cone is round (identity but
  // for the flattened forearm); a, b are given in that space.
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  bool has_linear = false;
  Eigen::Vector3d half = Eigen::Vector3d::Zero();

  // Slab polygon, in its (x, y) plane relative to a: inside iff n·q <= c for every edge,
  // stored as (nx, ny, c).
  std::array<Eigen::Vector3d, kMaxSlabCorners> edges{};
  std::array<Eigen::Vector2d, kMaxSlabCorners> corners{};  // the polygon, for distances
  int num_edges = 0;

  // Round cone constants for a ray from the origin (Quílez's names, see the .cc): ba = b − a,
  // m0 = |ba|², m1 = −ba·a, m5 = |a|², m7 = |b|², rr = ra − rb, d2 = m0 − rr², k0 the cone
  // quadratic's constant term. Sphere: m5 = |a|² − ra² (< 0: the camera is inside).
  Eigen::Vector3d ba = Eigen::Vector3d::Zero();
  double m0 = 0, m1 = 0, m5 = 0, m7 = 0, rr = 0, d2 = 0, k0 = 0;
  // Box, cylinder: the camera centre in local coordinates. Slab: a·normal, a·x, a·y.
  Eigen::Vector3d local_origin = Eigen::Vector3d::Zero();
};

/// A ray's first intersection: depth z (= the ray parameter) and the unit outward normal.
struct RayHit {
  double z = 0;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
};

RenderPrimitive makeSphere(const Eigen::Vector3d& centre, double radius);
/// The round cone from (a, ra) to (b, rb); a capsule when ra = rb. One sphere inside the
/// other degenerates to that sphere. `linear` (optional) maps camera coordinates to the space
/// where the cone is round: the renderer flattens the forearm with it.
RenderPrimitive makeRoundCone(const Eigen::Vector3d& a, double ra, const Eigen::Vector3d& b,
                              double rb, const Eigen::Matrix3d* linear = nullptr);
/// `size` = full edge lengths along the box's local axes.
RenderPrimitive makeBox(const RigidPose& cam_from_box, const Eigen::Vector3d& size);
/// Axis along the cylinder's local z, centred on its origin.
RenderPrimitive makeCylinder(const RigidPose& cam_from_cylinder, double diameter, double height);
/// The faces z = ±half_thickness of a prism over a convex polygon (corners in the plane of
/// x_axis, y_axis through `origin`, either orientation). Its side walls are left to capsules
/// along the edges, which together with it make the polygon swept by a sphere.
/// Precondition: 3 to kMaxSlabCorners corners of a convex polygon, unit orthogonal axes.
RenderPrimitive makeSlab(const Eigen::Vector3d& origin, const Eigen::Vector3d& x_axis,
                         const Eigen::Vector3d& y_axis, double half_thickness,
                         const Eigen::Vector2d* corners, int num_corners);
RenderPrimitive makePlane(const Eigen::Vector3d& unit_normal, double offset);

/// The first hit of the ray t·(x, y, 1), t > 0, with 0 < z < max_z; false when there is none
/// (including when the camera is inside the primitive).
bool intersect(const RenderPrimitive& p, const Eigen::Vector3d& ray, double max_z, RayHit* hit);

/// The signed distance from a point (camera frame) to the primitive's surface, < 0 inside.
/// Exact but for the flattened round cone (a bound there) and the slab (the distance to its
/// faces only, without the edge capsules). For tests and for the hand–object contact checks.
double signedDistance(const RenderPrimitive& p, const Eigen::Vector3d& point);

/// The pixels whose ray can meet the sphere (centre, radius): [u0, u1] × [v0, v1], clipped to
/// the image. False when none can (the sphere is behind the camera or off the image). A
/// sphere reaching the plane z = 0 gets the whole image.
bool screenBox(const CameraIntrinsics& camera, const Eigen::Vector3d& centre, double radius,
               int* u0, int* u1, int* v0, int* v1);

}  // namespace hotrack::internal
