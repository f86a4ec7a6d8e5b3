// minimal_track — the smallest program that tracks. It makes its own frames with the library's
// renderer (hotrack/render.h: a scripted right hand holding a 40×60×90 mm blue box, the "Rigid"
// script of hotrack/synth.h), calls Tracker::track() on each, and prints the result beside the
// script's true fingertips.
//
//   minimal_track [FRAMES]        (default 10)
//
// With a camera, the frames would come from a FrameSource instead (examples/openni2); the rest
// is the same.
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>
#include <hotrack/hotrack.h>

namespace {

int fail(const hotrack::Status& status) {
  std::fprintf(stderr, "minimal_track: %s\n", status.toString().c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The smallest program that tracks: renders a scripted right hand holding a box "
               "(the Rigid script), tracks each frame and prints the result beside the true "
               "fingertips."};
  int frames = 10;
  app.add_option("FRAMES", frames, "Frames to render and track (30 fps); 1 to 100000, default 10")
      ->check(CLI::Range(1, 100000));
  CLI11_PARSE(app, argc, argv);

  // The scene: its camera, hand, object and the object's colour range (sequenceInfo) are what
  // a recorded sequence's sequence.yaml would hold.
  auto script = hotrack::BenchmarkScript::create(hotrack::BenchmarkSequence::kRigid);
  if (!script) return fail(script.status());
  const hotrack::SequenceInfo info = script->sequenceInfo(hotrack::BenchmarkOptions());
  auto renderer = hotrack::Renderer::create(info.camera);
  if (!renderer) return fail(renderer.status());

  // The tracker, with the defaults for that camera and scene, and the object's model. The
  // defaults include the shipped part forests (E_s's labels); where they cannot be loaded, the
  // tracker runs without part labels.
  hotrack::TrackerOptions options = hotrack::TrackerOptions::forSequence(info);
  auto tracker = hotrack::Tracker::create(options);
  if (!tracker && options.part_classifier == hotrack::PartClassifierChoice::kForest) {
    std::printf("minimal_track: %s; tracking without part labels\n",
                tracker.status().toString().c_str());
    options.part_classifier = hotrack::PartClassifierChoice::kNone;
    tracker = hotrack::Tracker::create(options);
  }
  if (!tracker) return fail(tracker.status());
  auto object = hotrack::ObjectModel::fromShape(info.object);
  if (!object) return fail(object.status());
  (*tracker)->setObjectModel(*object);

  hotrack::RgbdFrame frame;
  hotrack::TrackResult result;  // reused: track() then allocates nothing
  hotrack::HandKinematics truth;
  for (int i = 0; i < frames; ++i) {
    const double t = i / info.fps;
    auto scene = script->sceneAt(t);
    if (!scene) return fail(scene.status());
    hotrack::Status status = renderer->render(*scene, &frame, nullptr);
    if (!status.ok()) return fail(status);
    frame.index = i;
    frame.timestamp_s = t;

    status = (*tracker)->track(frame.view(), &result);
    if (!status.ok()) return fail(status.withContext("frame " + std::to_string(i)));

    // The script knows where the fingertips really are.
    auto state = script->stateAt(t);
    if (!state) return fail(state.status());
    status = script->handModel().evaluate(state->hand_pose, &truth, false);
    if (!status.ok()) return fail(status);
    double error = 0;
    for (int f = 0; f < hotrack::kHandNumFingers; ++f) {
      error += (result.fingertips[std::size_t(f)] -
                truth.fingertip(static_cast<hotrack::HandFinger>(f)))
                   .norm();
    }
    const Eigen::Vector3d& index_tip = result.fingertips[1];
    std::printf("frame %2d: %-11s confidence %.2f  index tip (%6.1f, %6.1f, %6.1f) mm  "
                "fingertip error %5.1f mm  object %s  %.1f ms\n",
                i, hotrack::trackStatusName(result.status), result.confidence, index_tip.x(),
                index_tip.y(), index_tip.z(), error / hotrack::kHandNumFingers,
                result.has_object ? "yes" : "no", result.ms.total);
  }
  return 0;
}
