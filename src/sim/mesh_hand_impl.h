// What a hotrack::MeshHand holds, for the renderer. Private to src/sim.
#pragma once

#include "hotrack/mesh_hand.h"
#include "sim/mesh_hand.h"
#include "sim/mesh_hand_pose.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

struct MeshHand::Impl {
  internal::MeshHandData mesh;
  internal::MeshHandRig rig;
};

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack

namespace hotrack::internal {

struct MeshHandAccess {
  using Impl = MeshHand::Impl;
  static const Impl& impl(const MeshHand& hand) { return *hand.impl_; }
};

}  // namespace hotrack::internal
