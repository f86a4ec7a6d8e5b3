// hotrack/hotrack.h — the public API in one include, without OpenCV: the OpenCV interop and
// the overlays (hotrack/opencv.h, hotrack/input_overlay.h, hotrack/tracking_overlay.h) take
// cv::Mat and are included on their own, so that a program that does not use them does not
// compile OpenCV's headers.
#pragma once

#include "hotrack/camera.h"
#include "hotrack/data_mixture.h"
#include "hotrack/energy.h"
#include "hotrack/eval.h"
#include "hotrack/export.h"
#include "hotrack/frame.h"
#include "hotrack/frame_source.h"
#include "hotrack/gradient_check.h"
#include "hotrack/groundtruth.h"
#include "hotrack/hand_model.h"
#include "hotrack/input_pipeline.h"
#include "hotrack/mesh_hand.h"
#include "hotrack/object_model.h"
#include "hotrack/optimizer.h"
#include "hotrack/part_classifier.h"
#include "hotrack/pose.h"
#include "hotrack/render.h"
#include "hotrack/scene.h"
#include "hotrack/scene_pose.h"
#include "hotrack/segmentation.h"
#include "hotrack/sequence.h"
#include "hotrack/status.h"
#include "hotrack/synth.h"
#include "hotrack/tracked_table.h"
#include "hotrack/tracker.h"
#include "hotrack/version.h"
#include "hotrack/visibility.h"
