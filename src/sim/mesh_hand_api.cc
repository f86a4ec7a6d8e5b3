// hotrack::MeshHand: the loader and rig behind the public type.
#include "sim/mesh_hand_impl.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

MeshHand::MeshHand(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

Expected<MeshHand> MeshHand::load(const std::string& path) {
  Expected<internal::MeshHandData> mesh = internal::loadMeshHand(path);
  if (!mesh.ok()) return mesh.status();
  Expected<internal::MeshHandRig> rig = internal::buildMeshHandRig(*mesh);
  if (!rig.ok()) return rig.status().withContext(path);
  auto impl = std::make_shared<Impl>();
  impl->mesh = std::move(*mesh);
  impl->rig = *rig;
  return MeshHand(std::move(impl));
}

MeshHand MeshHand::mirrored() const {
  auto impl = std::make_shared<Impl>(*impl_);
  internal::mirrorMeshHand(&impl->mesh);
  // Reflection keeps every length and angle the rig checks: it cannot fail where the original
  // did not.
  impl->rig = internal::buildMeshHandRig(impl->mesh).value();
  return MeshHand(std::move(impl));
}

HandSide MeshHand::side() const { return impl_->rig.side; }
int MeshHand::vertexCount() const { return int(impl_->mesh.positions.size()); }
int MeshHand::triangleCount() const { return int(impl_->mesh.triangles.size()); }

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
